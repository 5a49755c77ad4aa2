// The opening example of each public header is mirrored in examples/headers/<name>.cpp, which the
// build compiles and CTest runs (with checks of what the example claims). This test keeps the two
// copies the same: the lines of the @code block after the header's "/// Example
// (examples/headers/<name>.cpp ..." line, with "///   " removed, equal the lines between the
// program's "// example begin" and "// example end" markers, with its two-space indent removed.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// Empty result when the header has no marked example.
std::vector<std::string> header_example(const fs::path& header, const std::string& name) {
  const auto lines = read_lines(header);
  const std::string marker = "/// Example (examples/headers/" + name + ".cpp";
  std::vector<std::string> code;
  std::size_t i = 0;
  while (i < lines.size() && lines[i].rfind(marker, 0) != 0) ++i;
  if (++i < lines.size() && lines[i] == "/// @code") ++i;
  for (; i < lines.size(); ++i) {
    if (lines[i] == "///")
      code.emplace_back();
    else if (lines[i].rfind("///   ", 0) == 0)
      code.push_back(lines[i].substr(6));
    else
      break;  // "/// @endcode"
  }
  while (!code.empty() && code.back().empty()) code.pop_back();
  return code;
}

std::vector<std::string> program_example(const fs::path& program) {
  const auto lines = read_lines(program);
  std::vector<std::string> code;
  bool inside = false;
  for (const auto& line : lines) {
    if (line == "  // example begin") {
      inside = true;
    } else if (line == "  // example end") {
      return code;
    } else if (inside) {
      code.push_back(line.size() >= 2 && line.rfind("  ", 0) == 0 ? line.substr(2) : line);
    }
  }
  return {};  // no complete block
}

// The public include directories: the library's, the verification studies', the configuration's.
std::vector<fs::path> include_dirs() {
  const fs::path root = HYPERARM_SOURCE;
  return {root / "lib" / "include" / "hyperarm", root / "verification" / "include" / "hyperarm",
          root / "config" / "include" / "hyperarm"};
}

// The public header <name>.hpp, wherever it lives ("" when none).
fs::path find_header(const std::string& name) {
  for (const auto& dir : include_dirs())
    if (fs::exists(dir / (name + ".hpp"))) return dir / (name + ".hpp");
  return {};
}

TEST(HeaderExamples, EachProgramMirrorsItsHeader) {
  const fs::path root = HYPERARM_SOURCE;
  int programs = 0;
  for (const auto& entry : fs::directory_iterator(root / "examples" / "headers")) {
    if (entry.path().extension() != ".cpp") continue;
    ++programs;
    const std::string name = entry.path().stem().string();
    const fs::path header = find_header(name);
    ASSERT_FALSE(header.empty()) << entry.path() << " mirrors no header";
    const auto in_program = program_example(entry.path());
    const auto in_header = header_example(header, name);
    ASSERT_FALSE(in_program.empty()) << entry.path() << ": no '// example begin' ... '// example end' block";
    ASSERT_FALSE(in_header.empty()) << header << ": no '// Example (examples/headers/" << name
                                    << ".cpp' block";
    ASSERT_EQ(in_header.size(), in_program.size()) << name << ": the header's example and the program differ";
    for (std::size_t i = 0; i < in_header.size(); ++i)
      EXPECT_EQ(in_header[i], in_program[i]) << name << ".hpp example, line " << i + 1;
  }
  EXPECT_GE(programs, 10);
}

// Every header that shows an example names its program, so no example escapes compilation.
TEST(HeaderExamples, EveryHeaderExampleIsCompiled) {
  const fs::path root = HYPERARM_SOURCE;
  for (const auto& dir : include_dirs())
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".hpp") continue;
      const std::string name = entry.path().stem().string();
      const auto lines = read_lines(entry.path());
      for (const auto& line : lines) {
        if (line.rfind("#pragma", 0) == 0) break;  // the opening comment only
        if (line.rfind("/// Example (", 0) == 0) {
          EXPECT_NE(line.find("examples/headers/" + name + ".cpp"), std::string::npos) << entry.path();
          EXPECT_TRUE(fs::exists(root / "examples" / "headers" / (name + ".cpp"))) << entry.path();
        }
      }
    }
}

// The lines between a program's "readme begin" and "readme end" comments, `indent` columns off.
std::vector<std::string> marked_block(const fs::path& program, std::size_t indent) {
  std::vector<std::string> code;
  bool in = false;
  for (const auto& line : read_lines(program)) {
    if (line.find("readme begin") != std::string::npos) {
      in = true;
    } else if (line.find("readme end") != std::string::npos) {
      break;
    } else if (in) {
      code.push_back(line.size() >= indent ? line.substr(indent) : std::string());
    }
  }
  return code;
}

// The README's code block right after the line naming `program` in backquotes.
std::vector<std::string> readme_block(const std::string& program) {
  const auto lines = read_lines(fs::path(HYPERARM_SOURCE) / "README.md");
  std::size_t i = 0;
  while (i < lines.size() && lines[i].find("`" + program + "`") == std::string::npos) ++i;
  while (i < lines.size() && lines[i].rfind("```", 0) != 0) ++i;
  std::vector<std::string> code;
  for (++i; i < lines.size() && lines[i].rfind("```", 0) != 0; ++i) code.push_back(lines[i]);
  return code;
}

// The README's first programs are the tested example files, line for line.
TEST(ReadmeExamples, AreTheTestedPrograms) {
  const fs::path root = HYPERARM_SOURCE;
  const auto cpp = marked_block(root / "examples" / "quickstart.cpp", 2);
  ASSERT_GE(cpp.size(), 5u);
  EXPECT_EQ(readme_block("examples/quickstart.cpp"), cpp);
  const auto py = marked_block(root / "examples" / "python" / "quickstart.py", 0);
  ASSERT_GE(py.size(), 5u);
  EXPECT_EQ(readme_block("examples/python/quickstart.py"), py);
}

}  // namespace

// Every convergence study of hyperarm (hyperarm/verification.hpp): one table per study in OUTDIR
// (default verification-results), a summary on stdout, exit status 1 if any study fails.
//   run_verification [--quick] [OUTDIR]
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "hyperarm/verification.hpp"

int main(int argc, char** argv) {
  bool quick = false;
  std::string outdir = "verification-results";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--quick") == 0)
      quick = true;
    else
      outdir = argv[i];
  }
  std::filesystem::create_directories(outdir);
  int failed = 0;
  for (const auto& v : hyperarm::run_verification(quick)) {
    const std::string text = "# " + v.study.name() + "\n# criterion: " + v.criterion +
                             (v.pass ? " -> pass\n" : " -> FAIL\n") + v.study.table();
    std::ofstream(std::filesystem::path(outdir) / (v.id + ".txt")) << text;
    std::cout << (v.pass ? "pass  " : "FAIL  ") << v.id << "\n";
    failed += v.pass ? 0 : 1;
  }
  std::cout << failed << " failed\n";
  return failed ? 1 : 0;
}

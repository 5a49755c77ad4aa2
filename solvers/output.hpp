// Output helpers of the command line, in one place: atomic writes, number formats, the config
// record as JSON, output directories and the progress bar.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "config.hpp"

namespace hyperarm::cli {

// Writes `text` to DIR/name through a temporary file and a rename: an interrupted run never
// leaves a half-written file under the final name.
void write_atomic(const std::filesystem::path& dir, const std::string& name, const std::string& text);
// A summary's text: `j` (an object) with the library's "version" (hyperarm::version()), indented,
// with one final newline.
std::string summary_json_text(nlohmann::json j);
// The files of one run as one set: the old manifest (summary.json) is removed first, every file
// is written through write_atomic, and the manifest, listing the files under "files", is written
// last. So a directory holds a manifest only beside the files it lists, never a mix of two runs.
void write_set(const std::filesystem::path& dir, const std::vector<std::pair<std::string, std::string>>& files,
               nlohmann::json manifest, const std::string& manifest_name = "summary.json");
// SIGINT/SIGTERM outside a campaign: remove the temporary file being written, say so, exit 130.
// (main installs it; campaigns replace it by their own clean stop while they run.)
void install_cleanup_handlers();

// Creates DIR (and parents) or throws ConfigError naming `option`.
std::filesystem::path output_directory(const std::string& dir, const std::string& option = "--out");

// %.*g of v (prec significant digits).
std::string fmt_g(double v, int prec = 6);
// The shortest text that reads back as v exactly ("nan" and "inf" for those).
std::string fmt_exact(double v);

// The comma-separated fields of one CSV row (an empty last field counts; no quoting: the rows
// hyperarm writes have none).
std::vector<std::string> split_fields(const std::string& line);

// What the change of variables is: the law (a table's fit: its degree and largest miss of a sample),
// travel time, the Robin coefficients, the tabulation's degree.
nlohmann::json tapered_json(const TaperedDesign& d, const Taper& taper);

// The resolved configuration as a JSON object (key -> value).
nlohmann::json to_json(const std::map<std::string, ConfigValue>& resolved);

// A stability map as CSV (header "<x>_scale,<y>_scale,abscissa") and as gnuplot blocks (one per x).
std::string map_csv(const StabilityMap& m);
std::string map_dat(const StabilityMap& m);

// Runs gnuplot on DIR/script in a private directory and moves the figures into DIR only when it
// succeeded; returns "" on success, else a note saying that no figures were drawn and why (the
// data files stay complete; DIR/gnuplot.log has gnuplot's words). The figures the script names
// (its `set output` lines) are removed from DIR first, so that a previous run's figures never
// stand beside this run's data when drawing fails. Throws Interrupted when ^C reached gnuplot.
std::string run_gnuplot(const std::filesystem::path& dir, const std::string& script);
// Signals during a campaign: after defer_interrupts() SIGINT and SIGTERM only raise the flag that
// interrupt_requested() reads (the campaign stops, keeps its rows and says so); otherwise they
// end the process at once (a temporary file removed, exit 130).
void defer_interrupts();
bool interrupt_requested();
// Work that did not stop within its grace period after a signal is abandoned (its threads left
// running): the command writes its outputs, and main ends the process by _Exit, after
// release_output_lock(), without joining them.
void abandon_work();
bool work_abandoned();
void release_output_lock();

// Whether a gnuplot executable is on PATH (looked up, not run: a hanging gnuplot cannot stall us).
bool gnuplot_available();
// The files the gnuplot script `text` writes: its `set output 'NAME'` lines (NAME.'.fmt' as the
// png and svg it stands for in a `do for [fmt in 'png svg']` loop).
std::vector<std::string> gnuplot_outputs(const std::string& text);

// Progress on stderr when `show`: on a terminal a bar redrawn in place ([=====     ] done/total
// what); elsewhere (a batch job's log) a line "done/total what" every 10 s or tenth, and at the end.
void progress_bar(bool show, int done, int total, const std::string& what);

}  // namespace hyperarm::cli

// The report of `hyperarm run`: the data files, the gnuplot script (columns read by name) and
// report.md, from the designs and the law runs. The driver (run_command.cpp) only computes.
#pragma once

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "config.hpp"
#include "hyperarm/control.hpp"
#include "hyperarm/export.hpp"
#include "hyperarm/studies.hpp"

namespace hyperarm::cli {

// The realistic law on one segment of the arm (each segment its own run, as `simulate` does).
struct SegmentRun {
  SegmentSpec spec;
  SimulationResult sim;
};

// The robustness section (MATH.md §9): the radius of each law, the stability maps of the design
// and of a robust design beside it (robustness.compare), and both on a perturbed plant.
struct RobustnessSection {
  std::vector<std::pair<const ControlLaw*, RobustRadius>> radii;  // per law of control_laws()
  StabilityMap map;                                               // the scenario's design
  RobustRadius robust_radius;                                     // the robust design (when given)
  StabilityMap robust_map;
  std::string robust_source;  // robustness.compare ("" = none)
  SegmentSpec robust;
  RobustnessOptions robust_options;  // the robust design's own robustness.* (its file's space and N)
  double perturbation = 1.1;         // a' = perturbation * a in the runs below
  SimulationResult perturbed, robust_perturbed;
  [[nodiscard]] bool has_robust() const { return !robust_source.empty(); }
};

// The exported controller (export.hpp) at export.sample_period beside the continuous design, on
// the scenario's own plant grid (report_export.cpp).
struct ExportSection {
  DiscreteController controller;
  ControllerRun run;           // the generated code (compiled) or the matrices' recursion
  double spectral_radius = 0;  // the sampled loop's
  PeriodScan periods;          // the first stable interval of sample periods (scan_sample_periods)
  double latency_ns = 0;       // the compiled step's median over 5 timings (0 when no compiler)
  std::string note;            // why there is no section, or no compiled code
  [[nodiscard]] bool ok() const { return controller.ok() && run.ok(); }
};

// The rod section (report_rod.cpp): the realistic law on the planar rod (rod.*, MATH.md §13).
struct RodSection {
  SegmentSpec spec;      // the scenario's segment with rod.model = rod
  SimulationResult run;  // its run (a lost rod: diverged, its record up to the loss)
};

struct ReportInput {
  const Scenario& sc;
  const ObserverDesign& design;        // corrected
  const ObserverDesign& paper_design;  // printed (4.23)-(4.24)
  const TriangleKernel& kappa;
  const SpectrumResult& proof;  // error system of the corrected design (collocation)
  const SpectrumResult& paper_proof;
  const std::vector<LawRun>& laws;     // laws[0] is the realistic law (output feedback)
  const std::vector<SegmentRun>& arm;  // laws[0] on each segment of the arm, from the base
  const RobustnessSection& robustness;
  const ExportSection& exported;
  const RodSection& rod;
  // A tapered segment's designs (corrected, printed): then `design`, `paper_design` and `kappa` are
  // theirs in the travel-time coordinate and the gains on the arm come from these. Null when uniform.
  const TaperedDesign* tapered = nullptr;
  const TaperedDesign* paper_tapered = nullptr;
  double proof_error = 0.0;  // max relative error of the 5 slowest modes
  bool proof_is_target =
      true;  // false with observer.damping: the error's own spectrum (FD) is the proof, proof_error its abscissa
  bool proof_ok = false, decay_ok = false;
};

// A figure's y range over the tip angles of the runs that stay on it: those whose tip error is
// smaller over the last quarter of the run than before (a diverging run's is larger), with the
// reference and a 5 % margin; gnuplot's own ("*:*") when no run stays.
struct TipRange {
  bool bounded = false;
  double lo = 0.0, hi = 0.0;
  [[nodiscard]] std::string gnuplot() const;                      // "lo:hi", or "*:*"
  [[nodiscard]] bool left_by(const SimulationResult& run) const;  // some tip angle outside it
};
TipRange tip_range(const std::vector<const SimulationResult*>& runs, double reference);

// The robustness section's data (map_design.dat, map_robust.dat, perturbed.csv), figures
// (gnuplot commands inside the script's terminal loop) and markdown (report_robustness.cpp).
void write_robustness_data(const std::filesystem::path& dir, const ReportInput& in);
std::string robustness_figures(const ReportInput& in);
void robustness_section(std::ostringstream& md, const ReportInput& in);

// The export section: exported.csv, its figure (inside the terminal loop), its markdown.
ExportSection run_export_section(const Scenario& sc);
void write_export_data(const std::filesystem::path& dir, const ReportInput& in);
std::string export_figures(const ReportInput& in);
void export_section(std::ostringstream& md, const ReportInput& in);

// The rod section: its run, rod.csv and rod_backbone.dat, its figures (inside the terminal loop),
// its markdown.
RodSection run_rod_section(const Scenario& sc, const LawRun& main, const SimulationOptions& so);
void write_rod_data(const std::filesystem::path& dir, const ReportInput& in);
std::string rod_figures(const ReportInput& in);
void rod_section(std::ostringstream& md, const ReportInput& in);

// timeseries.csv, kernel_k0.dat, kernel_k1.dat, gains.csv, eigenvalues.csv, backbone.dat.
void write_report_data(const std::filesystem::path& dir, const ReportInput& in);
// figures.gp: every PNG/SVG figure and arm.gif, reading the data files' columns by name.
std::string figures_script(const ReportInput& in);
// Runs gnuplot on figures.gp in dir; returns "" on success, else a note for the report.
std::string draw_figures(const std::filesystem::path& dir);
// report.md.
std::string report_markdown(const ReportInput& in, const std::string& figures_note);

}  // namespace hyperarm::cli

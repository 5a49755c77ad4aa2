// The exported controller as C99 (export.hpp): one struct, init / reset / step, the matrices as
// static const arrays; no allocation and no library.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "hyperarm/export.hpp"
#include "hyperarm/schedule.hpp"
#include "hyperarm/version.hpp"
#include "internal.hpp"

namespace hyperarm {

std::string export_detail::literal(double v, Precision p) {
  char buf[40];
  std::snprintf(buf, sizeof buf, p == Precision::float32 ? "%.9g" : "%.17g", v);
  std::string s = buf;
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  if (p == Precision::float32) s += 'f';
  return s;
}

namespace {

using export_detail::check_name;
using export_detail::literal;

std::string array(const std::string& name, const Eigen::MatrixXd& M, Precision p) {
  std::ostringstream os;
  os << "static const @REAL@ " << name;
  for (Eigen::Index r = 0; r < M.rows(); ++r) {
    if (r == 0) os << '[' << M.rows() << "][" << M.cols() << "] = {\n";
    os << "  {";
    for (Eigen::Index k = 0; k < M.cols(); ++k) os << (k ? ", " : "") << literal(M(r, k), p);
    os << "}" << (r + 1 < M.rows() ? ",\n" : "\n};\n");
  }
  return os.str();
}

std::string vector(const std::string& name, const Eigen::VectorXd& v, Precision p) {
  std::ostringstream os;
  os << "static const @REAL@ " << name << "[" << v.size() << "] = {";
  for (Eigen::Index k = 0; k < v.size(); ++k) os << (k ? ", " : "") << literal(v(k), p);
  os << "};\n";
  return os.str();
}

// <name>.h: the macros, the state's struct and the three functions' declarations.
// `text` as the body of a C comment: no "*/" to close it early nor "/*" to nest one, no control
// character (one line).
std::string comment_text(const std::string& text) {
  std::string out;
  for (char ch : text) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if (u < 0x20 || u == 0x7f) ch = ' ';
    if (!out.empty() && ((ch == '/' && out.back() == '*') || (ch == '*' && out.back() == '/'))) out += ' ';
    out += ch;
  }
  return out;
}

std::string header_text(const DiscreteController& c, const std::string& provenance, const std::string& name,
                        const std::string& upper) {
  const Precision p = c.options.precision;
  const int n = c.order(), m = c.inputs();
  const bool delay = c.options.delay_samples > 0;
  std::ostringstream h;
  h << "/* " << name << ".h: a discrete-time controller exported by hyperarm " << version() << ".\n"
    << (provenance.empty() ? "" : " * " + comment_text(provenance) + "\n")
    << " * x[k+1] = A x[k] + B [u[k] - u_ref; tau[k] - tau_ref], tau[k] = sat(C x[k] + D (u[k] - u_ref) + "
       "tau_ref)\n"
    << " * u = (y0, yl" << (m == 3 ? ", dyl/dt" : "") << "): the curvature sensors at s = 0 and s = l"
    << (m == 3 ? ", the tip's rate" : "") << ".\n"
    << " * Call " << name << "_step once every " << upper << "_SAMPLE_PERIOD seconds. */\n"
    << "#ifndef " << upper << "_H\n#define " << upper << "_H\n\n"
    << "#define " << upper << "_ORDER " << n << "\n"
    << "#define " << upper << "_INPUTS " << m << "\n"
    << "#define " << upper << "_SAMPLE_PERIOD " << literal(c.options.sample_period, Precision::float64)
    << "\n"
    << "#define " << upper << "_DELAY_SAMPLES " << c.options.delay_samples << "\n\n"
    << "typedef " << (p == Precision::float32 ? "float" : "double") << " @REAL@;\n\n"
    << "/* The controller's state. */\n"
    << "typedef struct {\n  @REAL@ x[" << std::max(n, 1) << "];\n"
    << "  @REAL@ pending; /* the torque to apply at the next sample (with a delay) */\n"
    << "  @REAL@ last;    /* the torque applied at the last sample, held when a reading is not finite */\n"
    << "  long rejected;  /* samples whose readings were not finite (not taken) */\n"
    << "  int started;      /* 0 until the first sample */\n"
    << "} " << name << ";\n\n"
    << "/* Sets the state to the design's initial one (the observer's initial guess). */\n"
    << "void " << name << "_init(" << name << "* c);\n"
    << "/* The same: back to the initial state. */\n"
    << "void " << name << "_reset(" << name << "* c);\n"
    << "/* One sample: the readings u[" << upper << "_INPUTS] in, the torque to apply until the\n"
    << " * next sample out (saturated" << (delay ? "; computed at the previous sample" : "")
    << "). Returns 0;\n"
    << " * 1 when a reading is NaN or infinite: it is not taken, the state is kept and the last\n"
    << " * torque held (c->rejected counts these samples). */\n"
    << "int " << name << "_step(" << name << "* c, const @REAL@ u[], @REAL@* tau);\n\n"
    << "#endif\n";
  return h.str();
}

}  // namespace

void export_detail::check_name(const std::string& name) {
  const bool identifier = !name.empty() && !std::isdigit(static_cast<unsigned char>(name[0])) &&
                          std::all_of(name.begin(), name.end(), [](char ch) {
                            return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_';
                          });
  if (!identifier) throw std::invalid_argument("generate_c: name '" + name + "' is not a C identifier");
  static const char* const keywords[] = {
      "auto",       "break",    "case",     "char",     "const", "continue", "default", "do",     "double",
      "else",       "enum",     "extern",   "float",    "for",   "goto",     "if",      "inline", "int",
      "long",       "register", "restrict", "return",   "short", "signed",   "sizeof",  "static", "struct",
      "switch",     "typedef",  "union",    "unsigned", "void",  "volatile", "while",   "_Bool",  "_Complex",
      "_Imaginary", "bool",     "true",     "false",    "main"};
  for (const char* k : keywords)
    if (name == k) throw std::invalid_argument("generate_c: name '" + name + "' is a C keyword or main");
  if (name[0] == '_' &&
      (name.size() == 1 || name[1] == '_' || std::isupper(static_cast<unsigned char>(name[1]))))
    throw std::invalid_argument("generate_c: name '" + name +
                                "' is reserved in C (a leading _ and a capital or _)");
}

bool DiscreteController::banded() const {
  const Eigen::Index n = A.rows();
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      if (std::abs(i - j) > 1 && A(i, j) != 0.0) return false;
  return n > 0;
}

long long DiscreteController::constants() const {
  const bool first = x0_input.size() > 0 && x0_input.cwiseAbs().maxCoeff() > 0.0;
  return (banded() ? 3 * A.rows() : A.size()) + B.size() + C.size() + D.size() + x0.size() +
         (first ? x0_input.size() : 0) + u_ref.size() + 2;
}

GeneratedCode generate_c(const DiscreteController& c, const std::string& provenance,
                         const std::string& name) {
  if (!c.ok()) throw std::invalid_argument("generate_c: the controller was not exported: " + c.message);
  check_name(name);
  std::string upper = name;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const Precision p = c.options.precision;
  const int n = c.order(), m = c.inputs();
  const bool delay = c.options.delay_samples > 0, saturated = std::isfinite(c.tau_max);
  const std::string header = header_text(c, provenance, name, upper);
  std::ostringstream s;
  s << "/* " << name << ".c: generated by hyperarm " << version() << " (see " << name << ".h). */\n"
    << "#include \"" << name << ".h\"\n\n";
  const bool banded = c.banded();  // A's three diagonals only
  if (banded) {
    Eigen::VectorXd lo = Eigen::VectorXd::Zero(n), di = c.A.diagonal(), up = Eigen::VectorXd::Zero(n);
    for (int i = 1; i < n; ++i) lo(i) = c.A(i, i - 1), up(i - 1) = c.A(i - 1, i);
    s << vector("A_LOWER", lo, p) << vector("A_DIAGONAL", di, p) << vector("A_UPPER", up, p);
  } else if (n > 0) {
    s << array("A", c.A, p);
  }
  const bool first = n > 0 && c.x0_input.size() > 0 && c.x0_input.cwiseAbs().maxCoeff() > 0.0;  // foh
  if (n > 0) s << array("B", c.B, p) << vector("C", c.C.transpose(), p) << vector("X0", c.x0, p);
  if (first) s << array("X0_INPUT", c.x0_input, p);
  s << vector("D", c.D.transpose(), p) << vector("U_REF", c.u_ref, p)
    << "static const @REAL@ TAU_REF = " << literal(c.tau_ref, p) << ";\n";
  if (saturated) s << "static const @REAL@ TAU_MAX = " << literal(c.tau_max, p) << ";\n";
  s << "\nvoid " << name << "_reset(" << name << "* c) {\n  int i;\n"
    << "  for (i = 0; i < " << std::max(n, 1) << "; ++i) c->x[i] = " << (n > 0 ? "X0[i]" : literal(0.0, p))
    << ";\n"
    << "  c->pending = "
    << (saturated ? "TAU_REF > TAU_MAX ? TAU_MAX : TAU_REF < -TAU_MAX ? -TAU_MAX : TAU_REF" : "TAU_REF")
    << ";\n  c->last = c->pending;\n  c->rejected = 0;\n  c->started = 0;\n}\n\n"
    << "void " << name << "_init(" << name << "* c) { " << name << "_reset(c); }\n\n"
    << "int " << name << "_step(" << name << "* c, const @REAL@ u[], @REAL@* tau) {\n"
    << "  @REAL@ du[" << m + 1 << "];\n  @REAL@ t = TAU_REF;\n  @REAL@ applied;\n  int i;\n";
  if (n > 0) s << "  int j;\n  @REAL@ next[" << n << "];\n";
  // Not finite: NaN != NaN, and inf - inf is NaN (no <math.h>: the code needs no library).
  s << "  for (i = 0; i < " << m
    << "; ++i)\n    if (u[i] != u[i] || u[i] - u[i] != 0) {\n      c->rejected += 1;\n"
    << "      *tau = c->last;\n      return 1;\n    }\n";
  s << "  for (i = 0; i < " << m << "; ++i) {\n    du[i] = u[i] - U_REF[i];\n    t += D[i] * du[i];\n  }\n";
  if (first)  // foh: the state at the first sample takes the first readings' share
    s << "  if (!c->started) {\n    for (i = 0; i < " << n << "; ++i)\n      for (j = 0; j < " << m
      << "; ++j) c->x[i] -= X0_INPUT[i][j] * du[j];\n  }\n";
  s << "  c->started = 1;\n";
  if (n > 0) s << "  for (j = 0; j < " << n << "; ++j) t += C[j] * c->x[j];\n";
  if (saturated) s << "  if (t > TAU_MAX) t = TAU_MAX;\n  if (t < -TAU_MAX) t = -TAU_MAX;\n";
  if (delay)
    s << "  applied = c->pending;\n  c->pending = t;\n";
  else
    s << "  applied = t;\n";
  s << "  du[" << m << "] = applied - TAU_REF;\n";
  if (n > 0)
    s << "  for (i = 0; i < " << n << "; ++i) {\n"
      << (banded ? "    @REAL@ a = A_DIAGONAL[i] * c->x[i];\n    if (i > 0) a += A_LOWER[i] * c->x[i - 1];\n"
                   "    if (i + 1 < " +
                       std::to_string(n) + ") a += A_UPPER[i] * c->x[i + 1];\n"
                 : "    @REAL@ a = 0;\n    for (j = 0; j < " + std::to_string(n) +
                       "; ++j) a += A[i][j] * c->x[j];\n")
      << "    for (j = 0; j < " << m + 1 << "; ++j) a += B[i][j] * du[j];\n    next[i] = a;\n  }\n"
      << "  for (i = 0; i < " << n << "; ++i) c->x[i] = next[i];\n";
  else
    s << "  (void)c;\n";
  s << "  c->last = applied;\n  *tau = applied;\n  return 0;\n}\n";
  GeneratedCode out{header, s.str()};
  for (std::string* text : {&out.header, &out.source})  // the arithmetic's type, named after the controller
    for (std::size_t at = text->find("@REAL@"); at != std::string::npos; at = text->find("@REAL@", at))
      text->replace(at, 6, name + "_real");
  return out;
}

namespace {

// name[rows.size()][M.rows()][M.cols()]: one matrix per design.
std::string stack(const std::string& name, const std::vector<Eigen::MatrixXd>& Ms, Precision p) {
  std::ostringstream os;
  os << "static const @REAL@ " << name << '[' << Ms.size() << "][" << Ms[0].rows() << "][" << Ms[0].cols()
     << "] = {\n";
  for (std::size_t i = 0; i < Ms.size(); ++i) {
    os << " {";
    for (Eigen::Index r = 0; r < Ms[i].rows(); ++r) {
      os << (r ? ",\n  {" : "{");
      for (Eigen::Index k = 0; k < Ms[i].cols(); ++k) os << (k ? ", " : "") << literal(Ms[i](r, k), p);
      os << "}";
    }
    os << "}" << (i + 1 < Ms.size() ? ",\n" : "\n};\n");
  }
  return os.str();
}

// The designs' member `get` as one matrix each.
template <class F>
std::vector<Eigen::MatrixXd> each(const ScheduledController& c, F get) {
  std::vector<Eigen::MatrixXd> out;
  for (std::size_t i = 0; i < c.designs.size(); ++i) out.emplace_back(get(c.designs[i], c.equilibria[i]));
  return out;
}

// The designs' row `get` stacked: one row per design.
template <class F>
Eigen::MatrixXd stack_rows(const ScheduledController& c, F get) {
  const std::vector<Eigen::MatrixXd> rows = each(c, get);
  Eigen::MatrixXd out(static_cast<Eigen::Index>(rows.size()), rows[0].cols());
  for (std::size_t i = 0; i < rows.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = rows[i].row(0);
  return out;
}

std::string scheduled_header(const ScheduledController& c, const std::string& provenance,
                             const std::string& name, const std::string& upper) {
  const int n = c.order(), m = c.inputs();
  std::ostringstream h;
  h << "/* " << name << ".h: a gain-scheduled discrete-time controller exported by hyperarm " << version()
    << ".\n"
    << (provenance.empty() ? "" : " * " + comment_text(provenance) + "\n") << " * " << c.points.size()
    << " designs along a path of set points; between two of them, their\n"
    << " * recursions blended linearly in the path's parameter p (the set point, or the base angle):\n"
    << " *   tau_i = C_i (w - E_i) + D_i (u - u_ref_i) + tau_ref_i\n"
    << " *   w'_i  = A_i (w - E_i) + B_i [u - u_ref_i; tau - tau_ref_i] + E_i\n"
    << " * u = (y0, yl" << (m == 3 ? ", dyl/dt" : "") << "): the curvature sensors at s = 0 and s = l"
    << (m == 3 ? ", the tip's rate" : "") << ".\n"
    << " * Call " << name << "_step once every " << upper << "_SAMPLE_PERIOD seconds. */\n"
    << "#ifndef " << upper << "_H\n#define " << upper << "_H\n\n"
    << "#define " << upper << "_ORDER " << n << "\n#define " << upper << "_INPUTS " << m << "\n"
    << "#define " << upper << "_POINTS " << c.points.size() << "\n"
    << "#define " << upper << "_SAMPLE_PERIOD " << literal(c.options.sample_period, Precision::float64)
    << "\n"
    << "#define " << upper << "_DELAY_SAMPLES " << c.options.delay_samples << "\n\n"
    << "typedef " << (c.options.precision == Precision::float32 ? "float" : "double") << " @REAL@;\n\n"
    << "/* The controller's state. */\n"
    << "typedef struct {\n  @REAL@ x[" << n << "];\n"
    << "  @REAL@ pending; /* the torque to apply at the next sample (with a delay) */\n"
    << "  @REAL@ last;    /* the torque applied at the last sample, held when an input is not finite */\n"
    << "  long rejected;  /* samples whose inputs were not finite (not taken) */\n"
    << "  int started;      /* 0 until the first sample */\n"
    << "} " << name << ";\n\n"
    << "/* The path's parameter at the designs, monotone (p is clamped to its ends). */\n"
    << "extern const @REAL@ " << upper << "_PATH[" << c.points.size() << "];\n\n"
    << "/* Sets the state to the initial one (the observer's initial guess, taken at the first sample). */\n"
    << "void " << name << "_init(" << name << "* c);\n"
    << "/* The same: back to the initial state. */\n"
    << "void " << name << "_reset(" << name << "* c);\n"
    << "/* One sample: the readings u[" << upper << "_INPUTS] and the path's parameter p in, the torque to\n"
    << " * apply until the next sample out. Returns 0; 1 when a reading or p is NaN or infinite: it is\n"
    << " * not taken, the state is kept and the last torque held (c->rejected counts these samples). */\n"
    << "int " << name << "_step(" << name << "* c, const @REAL@ u[], @REAL@ p, @REAL@* tau);\n\n"
    << "#endif\n";
  return h.str();
}

// The tables: the path, then every design's matrices and vectors, one row (or matrix) per design.
std::string scheduled_constants(const ScheduledController& c, const std::string& upper) {
  using M = Eigen::MatrixXd;
  using V = Eigen::VectorXd;
  using Dc = DiscreteController;
  const Precision p = c.options.precision;
  std::ostringstream s;
  s << "const @REAL@ " << upper << "_PATH[" << c.points.size() << "] = {";
  for (std::size_t i = 0; i < c.points.size(); ++i) s << (i ? ", " : "") << literal(c.points[i], p);
  s << "};\n"
    << stack("A", each(c, [](const Dc& d, const V&) { return d.A; }), p)
    << stack("B", each(c, [](const Dc& d, const V&) { return d.B; }), p)
    << stack("X0_INPUT", each(c, [](const Dc& d, const V&) { return d.x0_input; }), p)
    << array("C", stack_rows(c, [](const Dc& d, const V&) { return M(d.C); }), p)
    << array("D", stack_rows(c, [](const Dc& d, const V&) { return M(d.D); }), p)
    << array("U_REF", stack_rows(c, [](const Dc& d, const V&) { return M(d.u_ref.transpose()); }), p)
    << array("E", stack_rows(c, [](const Dc&, const V& e) { return M(e.transpose()); }), p)
    << array("X0", stack_rows(c, [](const Dc& d, const V&) { return M(d.x0.transpose()); }), p)
    << array("TAU_REF", stack_rows(c, [](const Dc& d, const V&) { return M(M::Constant(1, 1, d.tau_ref)); }),
             p);
  if (std::isfinite(c.tau_max)) s << "static const @REAL@ TAU_MAX = " << literal(c.tau_max, p) << ";\n";
  return s.str();
}

// reset, init and step.
std::string scheduled_functions(const ScheduledController& c, const std::string& name,
                                const std::string& upper) {
  const int n = c.order(), m = c.inputs(), np = static_cast<int>(c.points.size());
  const bool delay = c.options.delay_samples > 0, saturated = std::isfinite(c.tau_max);
  std::ostringstream s;
  const std::string sat0 =
      saturated ? "TAU_REF[0][0] > TAU_MAX ? TAU_MAX : TAU_REF[0][0] < -TAU_MAX ? -TAU_MAX : TAU_REF[0][0]"
                : "TAU_REF[0][0]";
  s << "\nvoid " << name << "_reset(" << name << "* c) {\n  int i;\n"
    << "  for (i = 0; i < " << n << "; ++i) c->x[i] = 0;\n"
    << "  c->pending = " << sat0 << ";\n  c->last = c->pending;\n  c->rejected = 0;\n  c->started = 0;\n}\n\n"
    << "void " << name << "_init(" << name << "* c) { " << name << "_reset(c); }\n\n"
    << "int " << name << "_step(" << name << "* c, const @REAL@ u[], @REAL@ p, @REAL@* tau) {\n"
    << "  int i, j, e, k = 0, d[2];\n  @REAL@ wt[2], lambda, t = 0, applied, du[" << m + 1 << "], dx[" << n
    << "], next[" << n << "];\n"
    << "  const @REAL@ dir = " << upper << "_PATH[" << np - 1 << "] > " << upper << "_PATH[0] ? 1 : -1;\n"
    << "  if (p != p || p - p != 0) {\n    c->rejected += 1;\n    *tau = c->last;\n    return 1;\n  }\n"
    << "  for (i = 0; i < " << m << "; ++i)\n    if (u[i] != u[i] || u[i] - u[i] != 0) {\n"
    << "      c->rejected += 1;\n      *tau = c->last;\n      return 1;\n    }\n"
    << "  while (k + 2 < " << np << " && (p - " << upper << "_PATH[k + 1]) * dir > 0) ++k;\n"
    << "  lambda = (p - " << upper << "_PATH[k]) / (" << upper << "_PATH[k + 1] - " << upper << "_PATH[k]);\n"
    << "  if (lambda < 0) lambda = 0;\n  if (lambda > 1) lambda = 1;\n"
    << "  d[0] = k;\n  d[1] = k + 1;\n  wt[0] = 1 - lambda;\n  wt[1] = lambda;\n"
    << "  if (!c->started) { /* the initial guess, the first readings' share, the torque pending at p */\n"
    << "    for (i = 0; i < " << n << "; ++i) c->x[i] = 0;\n    c->pending = 0;\n"
    << "    for (e = 0; e < 2; ++e) {\n      c->pending += wt[e] * TAU_REF[d[e]][0];\n"
    << "      for (i = 0; i < " << n << "; ++i) {\n"
    << "        @REAL@ a = X0[d[e]][i] + E[d[e]][i];\n"
    << "        for (j = 0; j < " << m << "; ++j) a -= X0_INPUT[d[e]][i][j] * (u[j] - U_REF[d[e]][j]);\n"
    << "        c->x[i] += wt[e] * a;\n      }\n    }\n"
    << (saturated ? "    if (c->pending > TAU_MAX) c->pending = TAU_MAX;\n    if (c->pending < -TAU_MAX) "
                    "c->pending = -TAU_MAX;\n"
                  : "")
    << "  }\n  c->started = 1;\n"
    << "  for (e = 0; e < 2; ++e) {\n    @REAL@ a = TAU_REF[d[e]][0];\n"
    << "    for (j = 0; j < " << m << "; ++j) a += D[d[e]][j] * (u[j] - U_REF[d[e]][j]);\n"
    << "    for (j = 0; j < " << n << "; ++j) a += C[d[e]][j] * (c->x[j] - E[d[e]][j]);\n"
    << "    t += wt[e] * a;\n  }\n";
  if (saturated) s << "  if (t > TAU_MAX) t = TAU_MAX;\n  if (t < -TAU_MAX) t = -TAU_MAX;\n";
  s << (delay ? "  applied = c->pending;\n  c->pending = t;\n" : "  applied = t;\n") << "  for (i = 0; i < "
    << n << "; ++i) next[i] = 0;\n"
    << "  for (e = 0; e < 2; ++e) {\n"
    << "    for (j = 0; j < " << m << "; ++j) du[j] = u[j] - U_REF[d[e]][j];\n"
    << "    du[" << m << "] = applied - TAU_REF[d[e]][0];\n"
    << "    for (j = 0; j < " << n << "; ++j) dx[j] = c->x[j] - E[d[e]][j];\n"
    << "    for (i = 0; i < " << n << "; ++i) {\n      @REAL@ a = E[d[e]][i];\n"
    << "      for (j = 0; j < " << n << "; ++j) a += A[d[e]][i][j] * dx[j];\n"
    << "      for (j = 0; j < " << m + 1 << "; ++j) a += B[d[e]][i][j] * du[j];\n"
    << "      next[i] += wt[e] * a;\n    }\n  }\n"
    << "  for (i = 0; i < " << n << "; ++i) c->x[i] = next[i];\n"
    << "  c->last = applied;\n  *tau = applied;\n  return 0;\n}\n";
  return s.str();
}

}  // namespace

GeneratedCode generate_c(const ScheduledController& c, const std::string& provenance,
                         const std::string& name) {
  if (!c.ok()) throw std::invalid_argument("generate_c: the controller was not exported: " + c.message);
  check_name(name);
  std::string upper = name;
  for (char& ch : upper) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
  const std::string source = "/* " + name + ".c: generated by hyperarm " + version() + " (see " + name +
                             ".h). */\n#include \"" + name + ".h\"\n\n" + scheduled_constants(c, upper) +
                             scheduled_functions(c, name, upper);
  GeneratedCode out{scheduled_header(c, provenance, name, upper), source};
  for (std::string* text : {&out.header, &out.source})
    for (std::size_t at = text->find("@REAL@"); at != std::string::npos; at = text->find("@REAL@", at))
      text->replace(at, 6, name + "_real");
  return out;
}

}  // namespace hyperarm

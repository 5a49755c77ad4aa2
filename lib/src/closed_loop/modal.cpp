// The nominal closed loop's costs from the modal solution of its targets (modal.hpp, MATH.md §10).
#include "hyperarm/modal.hpp"

#include <chrono>
#include <cmath>
#include <complex>
#include <numbers>
#include <stdexcept>

#include "hyperarm/fredholm.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/quadrature.hpp"
#include "core/timer.hpp"

namespace hyperarm {

void ModalOptions::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

std::string modal_inapplicability(const SegmentSpec& sp) {
  if (std::string why = nonlinearity(sp); !why.empty()) return why;
  if (sp.true_plant) {
    const PlantCoefficients& t = *sp.true_plant;
    if (t.a != sp.plant.a || t.b != sp.plant.b || t.c != sp.plant.c || t.d != sp.plant.d)
      return "the simulated plant (true_plant) is not the model";
  }
  if (!sp.taper.is_uniform()) return "the segment is tapered: its modes have no closed form";
  if (sp.controller.linearise == Linearisation::equilibrium && sp.reference.active)
    return "the design is linearised about an equilibrium (" + member_name<ControllerSpec>("linearise") +
           "): its reaction varies along the segment";
  const ControlLaw& law = control_law(sp.controller.type);
  if (!law.uses_kernel)
    return member_name<ControllerSpec>("type") + " = " + to_string(sp.controller.type) +
           " has no backstepping target";
  if (sp.controller.damping > 0)
    return "the controller target has a boundary damper (" + member_name<ControllerSpec>("damping") + " > 0)";
  if (sp.observer_options.variant != ObserverVariant::corrected)
    return member_name<ObserverDesignOptions>("variant") + " = paper has no target for its error";
  if (sp.observer.damping > 0)
    return "the observer error has a boundary damper (" + member_name<ObserverTarget>("damping") + " > 0)";
  if (sp.viscosity > 0)
    return "numerical viscosity belongs to the semi-discrete loop (" + member_name<SegmentSpec>("viscosity") +
           " > 0)";
  return "";
}

SchemeChoice choose_cost_scheme(const ClosedLoop& loop, TimeScheme requested) {
  if (requested != TimeScheme::automatic) return {requested, ""};
  if (modal_inapplicability(loop.spec()).empty())
    return {TimeScheme::modal, "auto: the nominal loop's modal solution, no time step and no grid"};
  SchemeChoice c = choose_scheme(loop, requested);
  c.reason += " (not modal: " + modal_inapplicability(loop.spec()) + ")";
  return c;
}

namespace {

using cd = std::complex<double>;
constexpr double pi = std::numbers::pi;

// The even solutions of g'' = r2 g, g(0) = 1, and their derivatives, as functions of r2 (entire):
// ch = cosh(sqrt(r2) x), sh = sqrt(r2) sinh(sqrt(r2) x) = ch', and shr = sinh(sqrt(r2) x) / sqrt(r2).
struct Even {
  double ch, sh, shr;
};
Even even(double r2, double x) {
  if (std::abs(r2) * x * x < 1e-6) {  // series: shr = x (1 + r2 x^2 / 6 + ...)
    const double u = r2 * x * x;
    return {1 + u / 2 + u * u / 24, r2 * x * (1 + u / 6 + u * u / 120), x * (1 + u / 6 + u * u / 120)};
  }
  if (r2 > 0) {
    const double r = std::sqrt(r2);
    return {std::cosh(r * x), r * std::sinh(r * x), std::sinh(r * x) / r};
  }
  const double k = std::sqrt(-r2);
  return {std::cos(k * x), -k * std::sin(k * x), std::sin(k * x) / k};
}

// int_0^l ch(r2, s) ch(r2', s) ds from the values at l.
double gram(double r2, const Even& e, double r2p, const Even& ep, double l) {
  // Distinct functions differ in r2 by at least the resonance gap (1e-6 / l^2, refused below).
  const double gap = r2 - r2p;
  if (gap != 0.0) return (e.sh * ep.ch - e.ch * ep.sh) / gap;
  return 0.5 * l + 0.5 * e.ch * e.shr;  // the same function: l/2 + sinh(2 r l) / (4 r)
}

// The two roots of mu^2 - b mu + w2 = 0 ('+' first); false when they (nearly) coincide: critical
// damping, where the closed forms below divide by their gap.
bool roots(double b, double w2, cd mu[2]) {
  const double disc = b * b / 4 - w2;
  const cd sq = std::sqrt(cd(disc, 0.0));
  mu[0] = b / 2 + sq;
  mu[1] = b / 2 - sq;
  return std::abs(disc) > 1e-8 * std::max(b * b / 4, std::abs(w2));
}

// A mode's time function x(t) with x(0) = x0, x'(0) = 0, as Re sum_k a_k e^{nu_k t}: one atom
// (a = 2 B+, nu = mu+) for a complex pair, two real atoms for real roots.
struct Atom {
  int mode;
  cd a, nu, E;  // E = e^{nu T}
};
int atom_count(const std::array<cd, 2>& mu) { return mu[0].imag() != 0 ? 1 : 2; }
void set_amplitudes(Atom* at, const std::array<cd, 2>& mu, double x0) {
  const cd B0 = -mu[1] * x0 / (mu[0] - mu[1]), B1 = mu[0] * x0 / (mu[0] - mu[1]);
  if (mu[0].imag() != 0) {
    at[0].a = 2.0 * B0;
  } else {
    at[0].a = B0.real();
    at[1].a = B1.real();
  }
}

// int_0^T e^{z t} dt = (E - 1) / z with E = e^{z T}; by its series when |z T| is small.
cd integral(cd z, cd E, double T) {
  const cd u = z * T;
  if (std::norm(u) > 0.0625) {
    const double n = std::norm(z);
    const cd e = E - 1.0;
    return {(e.real() * z.real() + e.imag() * z.imag()) / n, (e.imag() * z.real() - e.real() * z.imag()) / n};
  }
  cd term = T, sum = 0;  // T sum u^k / (k+1)!
  for (int k = 1; k < 16; ++k) {
    sum += term;
    term *= u / double(k + 1);
  }
  return sum;
}

// phi_n(x) for n < count by the recurrence cos((n+1) t) = 2 cos t cos(n t) - cos((n-1) t).
void cosine_modes(double x, double l, int count, double* out) {
  const double t = pi * x / l, c1 = std::cos(t), s0 = 1.0 / std::sqrt(l), s1 = std::sqrt(2.0 / l);
  double prev = 1.0, cur = c1;
  out[0] = s0;
  if (count > 1) out[1] = s1 * c1;
  for (int n = 2; n < count; ++n) {
    const double next = 2 * c1 * cur - prev;
    prev = cur;
    cur = next;
    out[n] = s1 * cur;
  }
}

// What every level of truncation shares: the modes' exponents, the spatial closed forms, the
// observer's amplitudes and its coupling, the Gram matrices, the time integrals of atom pairs.
struct Modal {
  double T = 0, l = 1, d = 1, tau_r = 0;
  int no = 0, nc = 0, ng = 0;  // observer modes, controller modes, observer modes in E
  std::vector<std::array<cd, 2>> mu_o, mu_c;  // the targets' roots
  std::vector<double> alpha0;                  // alpha_m(0) = <phi_m, (I - K) q~0>
  std::vector<double> w0;                      // <phi_n, (I - K_kappa) e0>
  std::vector<double> Fpsi, pm2;               // F[psi_m] (0 for state feedback), p_m^2
  // e = sum over the modes (observer m first, then controller n) of x_i(t) c_i ch(r2_i, s).
  std::vector<double> c, r2, fl;  // fl: the mode's share of tau - tau_r = e_s(l) / d
  std::vector<Even> at_l;
  // Gram of e's spatial functions; Gram of psi_m less the identity (E = R + R* + R*R in the cosine
  // basis: a continuous kernel, so its entries fall fast and ng modes of it suffice), m < ng.
  Eigen::MatrixXd Ge, Epsi;
  // Atoms of every mode (observer modes, then controller modes), the first atom of each mode, and
  // int_0^T e^{(nu_k + nu_j) t} dt (P) and int_0^T e^{(nu_k + conj nu_j) t} dt (Q) for k <= j.
  std::vector<Atom> atoms;
  std::vector<int> first;
  Eigen::MatrixXcd P, Q;
  void build_atoms() {
    first.clear();
    atoms.clear();
    for (int i = 0; i < no + nc; ++i) {
      const auto& mu = i < no ? mu_o[i] : mu_c[i - no];
      first.push_back(static_cast<int>(atoms.size()));
      for (int k = 0; k < atom_count(mu); ++k) atoms.push_back({i, 0.0, mu[k], std::exp(mu[k] * T)});
      if (i < no) set_amplitudes(&atoms[first.back()], mu, alpha0[i]);
    }
    first.push_back(static_cast<int>(atoms.size()));
    const int K = static_cast<int>(atoms.size());
    P.resize(K, K);
    Q.resize(K, K);
    for (int k = 0; k < K; ++k)
      for (int j = k; j < K; ++j) {
        const Atom &x = atoms[k], &y = atoms[j];
        P(k, j) = integral(x.nu + y.nu, x.E * y.E, T);
        Q(k, j) = integral(x.nu + std::conj(y.nu), x.E * std::conj(y.E), T);
      }
  }
};

struct Costs {
  double ise = 0, effort = 0, observer = 0, final_error = 0, max_tau = 0;
};

// The costs with the first no observer and nc controller modes (and the first ng observer modes in
// the Gram of psi). tau_dt > 0: max |tau| on the grid t_k = k dt as well.
Costs costs(const Modal& M, int no, int nc, int ng, double tau_dt) {
  const double T = M.T, l = M.l;
  std::vector<int> sel;  // atoms of the level, with the controller's amplitudes of this level
  std::vector<Atom> at = M.atoms;
  for (int k = M.first[0]; k < M.first[no]; ++k) sel.push_back(k);
  for (int n = 0; n < nc; ++n) {  // beta_n(0) = <phi_n, omega0 - omega_f(0)>
    const double kn2 = std::pow(n * pi / l, 2), sn = (n == 0 ? 1.0 : std::sqrt(2.0)) / std::sqrt(l);
    double b0 = M.w0[n];
    for (int m = 0; m < no; ++m)  // omega_f(0) = sum_m -F[psi_m] alpha_m(0) Z_m; <phi_n, Z_m> closed
      b0 += M.Fpsi[m] * M.alpha0[m] * sn * (n % 2 ? -1.0 : 1.0) / (M.pm2[m] + kn2);
    set_amplitudes(&at[M.first[M.no + n]], M.mu_c[n], b0);
    for (int k = M.first[M.no + n]; k < M.first[M.no + n + 1]; ++k) sel.push_back(k);
  }
  Costs out;
  double lin = 0;
  std::vector<double> vT(M.c.size(), 0.0);  // x_i(T)
  for (int k : sel) {
    lin += M.fl[at[k].mode] * (at[k].a * integral(at[k].nu, at[k].E, T)).real();
    vT[at[k].mode] += (at[k].a * at[k].E).real();
  }
  for (std::size_t ik = 0; ik < sel.size(); ++ik) {
    const int k = sel[ik];
    const Atom& x = at[k];
    const double fx = M.fl[x.mode];
    for (std::size_t ij = ik; ij < sel.size(); ++ij) {
      const int j = sel[ij];
      const Atom& y = at[j];
      const double u = (k == j ? 0.5 : 1.0) * (x.a * (y.a * M.P(k, j) + std::conj(y.a) * M.Q(k, j))).real();
      out.ise += M.Ge(x.mode, y.mode) * u;
      out.effort += fx * M.fl[y.mode] * u;
      if (x.mode == y.mode && x.mode < no) out.observer += u;  // Gram of psi = I + E
      if (x.mode < ng && y.mode < ng) out.observer += M.Epsi(x.mode, y.mode) * u;
    }
  }
  out.effort += M.tau_r * M.tau_r * T + 2 * M.tau_r * lin;
  double fe = 0;
  for (std::size_t i = 0; i < vT.size(); ++i)
    for (std::size_t j = 0; j < vT.size(); ++j) fe += M.Ge(i, j) * vT[i] * vT[j];
  out.final_error = std::sqrt(std::max(0.0, fe));
  if (tau_dt > 0) {  // tau at t_k = k dt by the recurrence e^{nu t_{k+1}} = e^{nu t_k} e^{nu dt}
    const long long steps = std::max<long long>(1, std::llround(std::ceil(T / tau_dt - 1e-9)));
    const double dt = T / steps;
    std::vector<cd> e, step;
    for (int k : sel) {
      e.push_back(M.fl[at[k].mode] * at[k].a);
      step.push_back(std::exp(at[k].nu * dt));
    }
    for (long long s = 0; s <= steps; ++s) {
      double tau = M.tau_r;
      for (std::size_t k = 0; k < e.size(); ++k) {
        tau += e[k].real();
        e[k] *= step[k];
      }
      out.max_tau = std::max(out.max_tau, std::abs(tau));
    }
  }
  return out;
}

// What both sides of the loop read: the coefficients, the law's coupling, the reference
// amplitude (q^r = amp * steady_shape), the initial states.
struct Setup {
  const SegmentSpec& sp;
  double a, b, c, l, cbar, cbc;
  bool coupled;
  int no, nc;
  double amp = 0.0;
  [[nodiscard]] double phi(int n, double s) const {
    return (n == 0 ? 1.0 : std::sqrt(2.0)) / std::sqrt(l) * std::cos(n * pi * s / l);
  }
  [[nodiscard]] double q0(double s) const { return sp.initial_shape ? sp.initial_shape(s) : 0.0; }
  [[nodiscard]] double qh0(double s) const { return sp.initial_guess ? sp.initial_guess(s) : 0.0; }
  [[nodiscard]] double e0(double s) const { return q0(s) - amp * steady_shape(sp.plant, s); }
};

// A side's refusal: its status and why ("" and success when there is none).
struct Refusal {
  Status status = Status::success;
  std::string message;
};

// Observer: one factorisation of I - K on Gauss–Legendre nodes serves all three uses. The smooth
// functions (I - K) q~0 and the coupling's adjoint g = (I - K)^{-*} h are interpolated from its
// nodes onto a finer rule for the projections onto phi_m: F[psi_m] = kappa(l,l) psi_m(l) +
// <kappa_s(l,.), psi_m> = kappa(l,l) phi_m(l) + <h, psi_m> with h = kappa(l,l) k0(l,.) + kappa_s(l,.)
// (psi(l) = phi(l) + int k0(l,z) psi(z) dz), and <h, (I - K)^{-1} phi_m> = <g, phi_m>. The
// oscillatory psi_m, m < ng, for the Gram, are solved on the nodes themselves.
Refusal observer_side(const ClosedLoop& loop, const Setup& u, const ModalOptions& o, Modal& M) {
  const double l = u.l;
  const int no = u.no;
  const ObserverKernels& ker = loop.observer().kernels;
  const FredholmOperator T([&ker](double s, double z) { return ker.k0(s, z); },
                           [&ker](double s, double z) { return ker.k1(s, z); }, l,
                           {.rule = FredholmRule::gauss_legendre, .nodes = std::max(16, M.ng + 12)});
  if (!T.ok()) return {Status::failed, "I - K on " + std::to_string(T.nodes().size()) + " nodes: " + T.summary().message};
  const TriangleKernel& kappa = loop.controller_kernel();
  const std::vector<double>& xd = T.nodes();
  const int nd = static_cast<int>(xd.size());
  const int qo = o.observer_nodes > 0 ? o.observer_nodes : no + 16;
  const QuadratureRule go = gauss_legendre(qo, 0.0, l);
  Eigen::MatrixXd interp(qo, nd);
  {
    const std::vector<double> bw = barycentric_weights(xd);
    std::vector<double> row(nd);
    for (int f = 0; f < qo; ++f) {
      barycentric_basis(xd, bw, go.nodes[f], row.data());
      for (int j = 0; j < nd; ++j) interp(f, j) = row[j];
    }
  }
  std::vector<double> qt0(nd), h(nd), modes(no);
  const double kll = kappa(l, l);
  for (int j = 0; j < nd; ++j) {
    qt0[j] = u.q0(xd[j]) - u.qh0(xd[j]);
    h[j] = kll * ker.k0(l, xd[j]) + kappa.at(l, xd[j]).ks;
  }
  const std::vector<double> wt0n = T.apply(qt0), gn = T.solve_adjoint_values(h);
  const Eigen::VectorXd wt0 = interp * Eigen::Map<const Eigen::VectorXd>(wt0n.data(), nd),
                        g = interp * Eigen::Map<const Eigen::VectorXd>(gn.data(), nd);
  M.alpha0.assign(no, 0.0), M.Fpsi.assign(no, 0.0), M.mu_o.resize(no), M.pm2.resize(no);
  for (int f = 0; f < qo; ++f) {
    cosine_modes(go.nodes[f], l, no, modes.data());
    for (int m = 0; m < no; ++m) {
      M.alpha0[m] += go.weights[f] * modes[m] * wt0(f);
      M.Fpsi[m] += go.weights[f] * modes[m] * g(f);
    }
  }
  for (int m = 0; m < no; ++m) {
    M.Fpsi[m] = u.coupled ? M.Fpsi[m] + kll * u.phi(m, l) : 0.0;
    if (!roots(u.b, u.a * std::pow(m * pi / l, 2) - u.cbar, M.mu_o[m].data()))
      return {Status::not_applicable, "observer target mode " + std::to_string(m) + " is critically damped"};
  }
  // The Gram of psi_m = (I - K)^{-1} phi_m, m < ng, less the identity.
  Eigen::MatrixXd Psi(nd, M.ng);
  std::vector<double> f(nd);
  for (int m = 0; m < M.ng; ++m) {
    for (int j = 0; j < nd; ++j) f[j] = u.phi(m, xd[j]);
    const FredholmSolution psi = T.solve_values(f);
    for (int j = 0; j < nd; ++j) Psi(j, m) = psi.values[j];
  }
  const Eigen::Map<const Eigen::VectorXd> W(T.weights().data(), nd);
  M.Epsi = Psi.transpose() * W.asDiagonal() * Psi - Eigen::MatrixXd::Identity(M.ng, M.ng);
  return {};
}

// The controller's quadrature rule on [0, l] (o.controller_nodes, or N_c + 8 nodes).
QuadratureRule controller_rule(const Setup& u, const ModalOptions& o) {
  return gauss_legendre(o.controller_nodes > 0 ? o.controller_nodes : u.nc + 8, 0.0, u.l);
}

// Controller: omega0 = (I - K_kappa) e0 on its nodes and its cosine coefficients; the free modes
// chi_n = phi_n(0) ch(-(n pi / l)^2 - lambda_c, s); the response to observer mode m,
// y_m = -F[psi_m] Z_m(0) ch(r_m^2, s), Z_m(0) = 1 / sh(p_m^2, l). Then the modes' values at l and
// their Gram.
Refusal controller_side(const ClosedLoop& loop, const Setup& u, const ModalOptions& o, Modal& M) {
  const double a = u.a, l = u.l, lc = (u.c - u.cbc) / a;
  const int no = u.no, nc = u.nc;
  const TriangleKernel& kappa = loop.controller_kernel();
  const QuadratureRule gc = controller_rule(u, o), unit = gauss_legendre(20, 0.0, 1.0);
  const int qc = static_cast<int>(gc.size());
  std::vector<double> om0(qc), modes(nc);
  for (int j = 0; j < qc; ++j) {
    const double s = gc.nodes[j];
    double v = u.e0(s);
    for (std::size_t k = 0; k < unit.size(); ++k) {
      const double z = s * unit.nodes[k];
      v -= s * unit.weights[k] * kappa(s, z) * u.e0(z);
    }
    om0[j] = gc.weights[j] * v;
  }
  M.w0.assign(nc, 0.0), M.mu_c.resize(nc);
  M.c.assign(no + nc, 0.0), M.r2.resize(no + nc), M.at_l.resize(no + nc);
  for (int j = 0; j < qc; ++j) {
    cosine_modes(gc.nodes[j], l, nc, modes.data());
    for (int n = 0; n < nc; ++n) M.w0[n] += modes[n] * om0[j];
  }
  for (int n = 0; n < nc; ++n) {
    if (!roots(u.b, a * std::pow(n * pi / l, 2) - u.cbc, M.mu_c[n].data()))
      return {Status::not_applicable, "controller target mode " + std::to_string(n) + " is critically damped"};
    M.c[no + n] = u.phi(n, 0.0);
    M.r2[no + n] = -(std::pow(n * pi / l, 2) + lc);
  }
  for (int m = 0; m < no; ++m) {
    M.pm2[m] = -std::pow(m * pi / l, 2) + (u.cbar - u.cbc) / a;
    M.r2[m] = -std::pow(m * pi / l, 2) + (u.cbar - u.c) / a;
    if (!u.coupled) continue;
    // Resonance: p_m^2 = -(k pi / l)^2 makes observer mode m an eigenvalue of the controller target.
    // The closed forms divide by the gap |x + (k pi)^2| (in units of 1 / l^2) and lose about
    // eps / gap of their precision: refused below 1e-6.
    const double x = M.pm2[m] * l * l, k = x < 0 ? std::round(std::sqrt(-x) / pi) : 0.0;
    if (std::abs(x + k * k * pi * pi) < 1e-6)
      return {Status::not_applicable,
              "observer target mode " + std::to_string(m) + " resonates with controller target mode " +
                  std::to_string(static_cast<int>(k)) + " (" + member_name<ObserverTarget>("cbar") + " - " +
                  member_name<ControllerSpec>("cbar") + " = a (m^2 - k^2) (pi / l)^2)"};
    M.c[m] = -M.Fpsi[m] / even(M.pm2[m], l).sh;
  }
  const int nt = no + nc;
  M.fl.resize(nt);
  for (int i = 0; i < nt; ++i) {
    M.at_l[i] = even(M.r2[i], l);
    M.fl[i] = M.c[i] * M.at_l[i].sh / u.sp.plant.d;
  }
  M.build_atoms();
  M.Ge.resize(nt, nt);
  for (int i = 0; i < nt; ++i)
    for (int j = i; j < nt; ++j)
      M.Ge(i, j) = M.Ge(j, i) = M.c[i] * M.c[j] * gram(M.r2[i], M.at_l[i], M.r2[j], M.at_l[j], l);
  return {};
}

// tau(0) from the initial state itself: the modal sum converges slowest there (the data are
// incompatible with the boundary condition at the tip), and the largest |tau| is often at t = 0.
double initial_torque(const ClosedLoop& loop, const Setup& u, const ModalOptions& o, const Modal& M) {
  const TriangleKernel& kappa = loop.controller_kernel();
  const QuadratureRule gc = controller_rule(u, o);
  auto x0 = [&](double s) { return (u.coupled ? u.qh0(s) : u.q0(s)) - u.amp * steady_shape(u.sp.plant, s); };
  double F = kappa(u.l, u.l) * x0(u.l);
  for (std::size_t j = 0; j < gc.size(); ++j) F += gc.weights[j] * kappa.at(u.l, gc.nodes[j]).ks * x0(gc.nodes[j]);
  return M.tau_r + F / u.sp.plant.d;
}

// Three truncations, N, N/2, N/4; the costs converge like N^-3 with a regular expansion, so
// Richardson's extrapolation removes N^-3, then N^-4; the once-extrapolated value's change from
// N/2 to N is the (conservative) error estimate. Without o.estimate_error (or below 8 modes) the
// plain sums at N.
void extrapolated_costs(const Modal& M, const ModalOptions& o, const Costs& c0, ModalCosts& res) {
  const int no = M.no, nc = M.nc;
  auto pick = [](const Costs& x, int k) { return k == 0 ? x.ise : k == 1 ? x.effort : x.observer; };
  double* value[3] = {&res.ise, &res.effort, &res.observer_ise};
  double* error[3] = {&res.ise_error, &res.effort_error, &res.observer_error};
  if (!(o.estimate_error && no >= 8 && nc >= 8)) {
    for (int k = 0; k < 3; ++k) *value[k] = pick(c0, k);
    return;
  }
  const Costs c1 = costs(M, no / 2, nc / 2, std::min(M.ng, no / 2), 0.0);
  const Costs c2 = costs(M, no / 4, nc / 4, std::min(M.ng, no / 4), 0.0);
  for (int k = 0; k < 3; ++k) {
    const double j0 = pick(c0, k), j1 = pick(c1, k), j2 = pick(c2, k);
    const double d0 = j0 - j1, d1 = j1 - j2, ratio = d1 / d0;
    if (std::abs(d0) > 1e-14 * std::abs(j0) && ratio > 5 && ratio < 12) {
      // The value: twice extrapolated (N^-3, then N^-4). The estimate: the change of the once
      // extrapolated value from N/2 to N, a bound on that one's error and so (with the second
      // correction one order smaller) a conservative one on the value's. The second
      // correction's own size, (r0 - r1) / 15, is no bound: at a few per cent of random
      // designs the N/4 truncation is not yet asymptotic enough for it.
      const double r0 = j0 + d0 / 7, r1 = j1 + d1 / 7, r = r0 + (r0 - r1) / 15;
      *value[k] = r;
      *error[k] = std::abs(r0 - r1) + 1e-15 * std::abs(r);
    } else {  // not in the asymptotic range: the plain sum, its change as the bound
      *value[k] = j0;
      *error[k] = std::abs(d0) + 1e-15 * std::abs(j0);
    }
  }
}

}  // namespace

ModalCosts modal_costs(const ClosedLoop& loop, double t_end, const ModalOptions& o) {
  o.validate();
  Range::positive().check("t_end", t_end);
  if (!loop.ok()) throw std::logic_error("modal_costs: the loop was not built: " + loop.message());
  const auto t0 = detail::Clock::now();
  ModalCosts res;
  const SegmentSpec& sp = loop.spec();
  auto fail = [&](Status st, std::string msg) {
    res.status = st;
    res.message = std::move(msg);
    return res;
  };
  if (std::string why = modal_inapplicability(sp); !why.empty()) return fail(Status::not_applicable, why);
  const PlantCoefficients& p = sp.plant;
  Setup u{sp, p.a, p.b, p.c, p.l, sp.observer.cbar, sp.controller.cbar,
          control_law(sp.controller.type).uses_observer_state, o.observer_modes, o.controller_modes};
  Modal M;
  M.T = t_end, M.l = p.l, M.d = p.d, M.no = u.no, M.nc = u.nc, M.ng = std::min(u.no, o.gram_modes);
  if (sp.reference.active) {
    const ReachableReference ref =
        reachable_reference(p, sp.reference.curve ? sp.reference.curve(p.l) : sp.reference.tip_angle);
    u.amp = ref.amplitude;
    M.tau_r = ref.torque;
  }
  for (const auto& side : {observer_side, controller_side})
    if (const Refusal r = side(loop, u, o, M); r.status != Status::success) return fail(r.status, r.message);
  res.spectral_abscissa = std::max(M.mu_o[0][0].real(), M.mu_c[0][0].real());
  const Costs c0 = costs(M, u.no, u.nc, M.ng, o.tau_interval);
  res.max_abs_tau = std::max(c0.max_tau, std::abs(initial_torque(loop, u, o, M)));
  res.final_error = c0.final_error;
  res.observer_modes = u.no, res.controller_modes = u.nc;
  extrapolated_costs(M, o, c0, res);
  for (double v : {res.ise, res.effort, res.observer_ise, res.final_error, res.max_abs_tau})
    if (!std::isfinite(v)) return fail(Status::failed, "a modal cost is not finite");
  res.status = Status::success;
  res.wall_time_s = detail::seconds_since(t0);
  return res;
}

}  // namespace hyperarm

#include "hyperarm/closed_loop.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "hyperarm/plant.hpp"
#include "hyperarm/rules.hpp"
#include "core/timer.hpp"
#include "observer/spectrum_detail.hpp"
#include "plant_rows.hpp"

namespace hyperarm {

void SensorSpec::validate(const std::string& prefix) const { check_fields(*this, fields(), prefix); }

SegmentSpec default_scenario() {
  SegmentSpec s;
  const double l = s.plant.l;
  s.initial_shape = [l](double x) { return DefaultScenario::offset + DefaultScenario::bend * (x / l) * (x / l); };
  s.initial_guess = [](double) { return DefaultScenario::guess; };
  s.reference.active = true;
  s.reference.tip_angle = DefaultScenario::tip_angle;
  return s;
}

void SegmentSpec::validate(const std::string& prefix) const {
  const auto name = [&prefix](const std::string& f) { return field_name(prefix, f); };
  plant.validate(name("plant"));
  observer.validate(name("observer"));
  controller.validate(name("controller"));
  observer_options.validate(name("observer_options"));
  if (plant.b >= 0.0)
    throw FieldError(name("plant.b"), "must be < 0 for a decaying observer target (w_tt = a w_ss + b w_t + cbar w), got " +
                                          format_number(plant.b));
  if (observer.cbar >= 0.0)
    throw FieldError(name("observer.cbar"),
                     "must be < 0 for a decaying observer target, got " + format_number(observer.cbar));
  if (control_law(controller.type).uses_kernel && controller.cbar >= 0.0)
    throw FieldError(name("controller.cbar"),
                     "must be < 0 for a decaying controller target, got " + format_number(controller.cbar));
  if (!(tau_max > 0.0)) throw FieldError(name("tau_max"), "must be > 0, got " + format_number(tau_max));
  sensors.validate(name("sensors"));
  taper.validate(name("taper"));
  check_fields(*this, fields(), prefix);
  if (space == SpaceScheme::spectral) SpaceGrid::degree_range.check(name("N"), N, "(the spectral degree)");
  if (reference.active) require_finite(name("reference.tip_angle"), reference.tip_angle);
  if (reference.active && reference.curve && controller.linearise == Linearisation::equilibrium)
    throw FieldError(name("reference.curve"),
                     "cannot be followed by a design linearised about an equilibrium (controller.linearise = "
                     "equilibrium holds the equilibrium through reference.tip_angle)");
  if (true_plant) {
    true_plant->validate(name("true_plant"));
    if (true_plant->l != plant.l) throw FieldError(name("true_plant.l"), "must equal the model's l");
  }
  rod.validate(name("rod"));
  if (rod.model == PlantModel::rod) (void)Rod(rod_parameters(true_plant ? *true_plant : plant, rod, taper, name("rod")));
}

namespace {
using Trip = Eigen::Triplet<double>;
}

void ClosedLoop::fail(Status s, const std::string& message) {
  status_ = s;
  message_ = message;
}

ClosedLoop::ClosedLoop(const SegmentSpec& spec) : spec_(spec) {
  spec_.validate();
  grid_ = hyperarm::space_grid(spec_.space, spec_.plant.l, spec_.N);
  design_taper_ = truth_taper_ = spec_.taper;
  if (!linearise() || !design() || !build_reference()) return;
  const PlantCoefficients truth = spec_.true_plant ? *spec_.true_plant : spec_.plant;
  build_load(truth);
  std::vector<Trip> t;
  assemble_open(t, truth, Mopen_, By_, Btau_);
  const ControlLaw& law = control_law(spec_.controller.type);
  feedback_ = law.build({.model = spec_.plant,
                         .controller = spec_.controller,
                         .observer = observer_,
                         .kappa = kappa_,
                         .functional = functional_,
                         .s = grid_.s,
                         .w = grid_.w,
                         .reference = qr_,
                         .reference_torque = tau_r_,
                         .tracking = spec_.reference.active,
                         .layout = layout()});
  assemble_closed(std::move(t), By_, Btau_, M_);
  bias_ = Eigen::VectorXd::Zero(size());
  if (equilibrium_) {  // the observer's load c r sin q^ + G sin(phi - q^) linearised about q^r: its constant part
    const StateLayout L = layout();
    const SegmentWeight g = segment_weight(spec_);
    for (int j = 0; j < nodes(); ++j) {
      const double s = grid_.s[j], q = qr_(j), l = spec_.plant.l;
      bias_(L.v_hat() + j) =
          (spec_.plant.c * spec_.taper.r(s, l) * (std::sin(q) - q * std::cos(q)) +
           g.beyond(s, l, spec_.taper) * (std::sin(g.angle - q) + q * std::cos(g.angle - q))) /
          spec_.taper.i(s, l);
    }
  }
  f_ = Btau_ * feedback_.tau0 + bias_;
  status_ = Status::success;
}

void ClosedLoop::check_truth(const PlantCoefficients& truth, const char* caller) const {
  if (!ok()) throw std::logic_error(std::string(caller) + ": the loop was not built: " + message_);
  truth.validate("truth");
  if (truth.l != spec_.plant.l) throw FieldError("truth.l", "must equal the model's l");
}

SparseMatrix ClosedLoop::matrix_for(const PlantCoefficients& truth) const {
  check_truth(truth, "ClosedLoop::matrix_for");
  std::vector<Trip> t;
  SparseMatrix Mopen, M;
  Eigen::MatrixXd By;
  Eigen::VectorXd Btau;
  assemble_open(t, truth, Mopen, By, Btau);
  assemble_closed(std::move(t), By, Btau, M);
  return M;
}

ClosedLoop ClosedLoop::with_truth(const PlantCoefficients& truth) const {
  check_truth(truth, "ClosedLoop::with_truth");
  ClosedLoop out = *this;
  out.spec_.true_plant = truth;
  out.build_load(truth);
  std::vector<Trip> t;
  out.assemble_open(t, truth, out.Mopen_, out.By_, out.Btau_);
  out.assemble_closed(std::move(t), out.By_, out.Btau_, out.M_);
  out.f_ = out.Btau_ * feedback_.tau0 + bias_;
  return out;
}

bool ClosedLoop::design() {
  const PlantCoefficients& p = spec_.plant;
  const bool uses_kernel = control_law(spec_.controller.type).uses_kernel;
  if (!design_taper_.is_uniform()) return design_tapered_segment(uses_kernel);
  observer_ = design_observer(p, spec_.observer, spec_.observer_options);
  if (!observer_.ok()) {
    fail(observer_.status, "observer design failed: " + observer_.message);
    return false;
  }
  k00_ = observer_.k00;
  k01_ = observer_.k01;
  k10_ = [g = observer_.k10](double s) { return g(s); };
  k11_ = [g = observer_.k11](double s) { return g(s); };
  if (uses_kernel) {
    GoursatOptions ko = spec_.observer_options.kernel;
    if (spec_.observer_options.closed_form_kernels) ko.method = GoursatMethod::exact;
    kappa_ = solve_controller_kernel(p, spec_.controller.cbar, ko);
    if (!kappa_.ok()) {
      fail(Status::kernel_failed, "controller kernel failed: " + kappa_.solution().summary().message);
      return false;
    }
    functional_ = backstepping_functional(kappa_, p, spec_.controller.damping);
  }
  return true;
}

SegmentWeight segment_weight(const SegmentSpec& spec) {
  SegmentWeight g;
  g.angle = spec.rod.gravity_angle;
  if (spec.rod.model == PlantModel::linear || spec.rod.gravity == 0.0) return g;
  const RodParameters p = rod_parameters(spec.plant, spec.rod);
  g.per_inertia = p.rho_A * p.gravity / p.I_rho;
  return g;
}

namespace {

// The profiles that carry the load linearised about q(s) (MATH.md §14, §15): the foundation
// r cos q and, with a weight, the additive reaction -G cos(phi - q).
void linearise_profiles(Taper& t, const SegmentSpec& spec, const std::function<double(double)>& q) {
  const double l = spec.plant.l;
  const SegmentWeight g = segment_weight(spec);
  t.foundation_fn = [base = spec.taper, q, l](double s) { return base.r(s, l) * std::cos(q(s)); };
  t.reaction_fn = nullptr;
  if (g.active())
    t.reaction_fn = [base = spec.taper, q, l, g](double s) {
      return -g.beyond(s, l, base) * std::cos(g.angle - q(s));
    };
}

}  // namespace

DesignProfiles design_profiles(const SegmentSpec& spec) {
  DesignProfiles d;
  d.taper = spec.taper;
  d.status = Status::success;
  if (spec.controller.linearise != Linearisation::equilibrium || !spec.reference.active) return d;
  auto eq = std::make_shared<NonlinearEquilibrium>(
      nonlinear_equilibrium(spec.plant, spec.reference.tip_angle, spec.taper,
                            EquilibriumOptions{.near_base = spec.controller.branch}, segment_weight(spec)));
  d.wall_time_s = eq->wall_time_s;
  if (!eq->ok()) {
    d.status = eq->status;
    d.message = member_name<ControllerSpec>("linearise") + " = equilibrium: " + eq->message;
    return d;
  }
  linearise_profiles(d.taper, spec, [eq](double s) { return eq->shape(s); });
  d.equilibrium = std::move(eq);
  return d;
}

bool designed_with_profiles(const SegmentSpec& spec) {
  return !spec.taper.is_uniform() ||
         (spec.controller.linearise == Linearisation::equilibrium && spec.reference.active);
}

TaperedDesign design_tapered(const SegmentSpec& spec, bool with_controller) {
  const DesignProfiles d = design_profiles(spec);
  if (!d.ok()) {
    TaperedDesign out;
    out.status = d.status;
    out.message = d.message;
    return out;
  }
  return design_tapered(spec.plant, d.taper, spec.observer, spec.observer_options,
                        with_controller ? std::optional(spec.controller) : std::nullopt);
}

bool ClosedLoop::design_tapered_segment(bool uses_kernel) {
  auto d = std::make_shared<TaperedDesign>(
      design_tapered(spec_.plant, design_taper_, spec_.observer, spec_.observer_options,
                     uses_kernel ? std::optional(spec_.controller) : std::nullopt));
  if (!d->ok()) {
    fail(d->status, "tapered design failed: " + d->message);
    return false;
  }
  observer_ = d->observer;
  kappa_ = d->kappa;
  functional_ = d->law;
  k00_ = d->k00;
  k01_ = d->k01;
  k10_ = [d](double s) { return d->k10(s); };
  k11_ = [d](double s) { return d->k11(s); };
  tapered_ = std::move(d);
  return true;
}

bool ClosedLoop::linearise() {
  DesignProfiles d = design_profiles(spec_);
  if (!d.ok()) {
    fail(d.status, d.message);
    return false;
  }
  design_taper_ = std::move(d.taper);
  equilibrium_ = std::move(d.equilibrium);
  return true;
}

bool ClosedLoop::build_reference() {
  const PlantCoefficients& p = spec_.plant;
  const int n = nodes();
  qr_ = Eigen::VectorXd::Zero(n);
  if (!spec_.reference.active) return true;
  if (equilibrium_) {
    tau_r_ = equilibrium_->torque;
    shape_ = [eq = equilibrium_](double s) { return eq->shape(s); };
  } else {
    const auto& curve = spec_.reference.curve;
    const double tip = curve ? curve(p.l) : spec_.reference.tip_angle;
    const ReachableReference ref =
        tapered_ ? reachable_reference(p, tapered_->map, spec_.taper, tip) : reachable_reference(p, tip);
    if (!ref.ok()) {
      fail(ref.status, "reference: " + ref.message);
      return false;
    }
    tau_r_ = ref.torque;
    if (tapered_)
      shape_ = [d = tapered_, A = ref.amplitude](double s) { return A * d->map.steady_shape(s); };
    else
      shape_ = [p, A = ref.amplitude](double s) { return A * steady_shape(p, s); };
  }
  for (int j = 0; j < n; ++j) qr_(j) = shape_(grid_.s[j]);
  if (const auto& curve = spec_.reference.curve) {
    Eigen::VectorXd diff(n);
    for (int j = 0; j < n; ++j) diff(j) = curve(grid_.s[j]) - qr_(j);
    projection_error_ = grid_.norm(diff);
  }
  return true;
}

void ClosedLoop::build_load(const PlantCoefficients& truth) {
  truth_taper_ = spec_.taper;
  load_weight_.resize(0);
  load_cos_.resize(0);
  if (spec_.rod.model != PlantModel::sine_gordon) return;
  const int n = nodes();
  const double l = spec_.plant.l;
  const SegmentWeight g = segment_weight(spec_);
  if (shape_ || g.active())
    linearise_profiles(truth_taper_, spec_,
                       shape_ ? shape_ : std::function<double(double)>([](double) { return 0.0; }));
  load_weight_.resize(n);
  load_cos_.resize(n);
  const int weighted = g.active() ? n : 0;  // the weight's terms only where there is one
  weight_.resize(weighted);
  weight_cos_.resize(weighted);
  weight_angle_ = g.angle;
  for (int j = 0; j < n; ++j) {
    const double s = grid_.s[j];
    load_weight_(j) = truth.c * spec_.taper.r(s, l) / spec_.taper.i(s, l);
    load_cos_(j) = std::cos(qr_(j));
  }
  for (int j = 0; j < weighted; ++j) {
    weight_(j) = g.beyond(grid_.s[j], l, spec_.taper) / spec_.taper.i(grid_.s[j], l);
    weight_cos_(j) = std::cos(g.angle - qr_(j));
  }
}

Eigen::VectorXd ClosedLoop::load(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd out = Eigen::VectorXd::Zero(size());
  const StateLayout L = layout();
  for (Eigen::Index j = 0; j < load_weight_.size(); ++j) {
    const double q = x(L.q() + j);
    out(L.v() + j) = load_weight_(j) * (std::sin(q) - load_cos_(j) * q);
  }
  for (Eigen::Index j = 0; j < weight_.size(); ++j) {
    const double q = x(L.q() + j);
    out(L.v() + j) += weight_(j) * (std::sin(weight_angle_ - q) + weight_cos_(j) * q);
  }
  return out;
}

Eigen::VectorXd ClosedLoop::load_slope(const Eigen::Ref<const Eigen::VectorXd>& x) const {
  Eigen::VectorXd out(load_weight_.size());
  for (Eigen::Index j = 0; j < out.size(); ++j) out(j) = load_weight_(j) * (std::cos(x(j)) - load_cos_(j));
  for (Eigen::Index j = 0; j < weight_.size(); ++j)
    out(j) -= weight_(j) * (std::cos(weight_angle_ - x(j)) - weight_cos_(j));
  return out;
}

namespace detail {

void add_plant_rows(std::vector<Eigen::Triplet<double>>& t, const SpaceGrid& g, const PlantCoefficients& p,
                    const Taper& taper, int row_v, int col_q, int col_v) {
  const int n = g.N + 1;
  const double l = p.l;
  const bool uniform = taper.is_uniform();
  for (int j = 0; j < n; ++j) {
    const double s = g.s[j];
    t.emplace_back(row_v + j, col_q + j, uniform ? p.c : taper.reaction(p.c, s, l) / taper.i(s, l));
    t.emplace_back(row_v + j, col_v + j, p.b);
  }
  if (uniform) {
    add_neumann_laplacian(t, g, p.a, row_v, col_q);
    return;
  }
  add_profile_laplacian(
      t, g, [&taper, l](double s) { return taper.e(s, l); }, [&taper, l](double s) { return taper.i(s, l); },
      p.a, row_v, col_q);
}

double boundary_flux(const SpaceGrid& g, const PlantCoefficients& p, const Taper& taper, int j) {
  return g.boundary(taper.is_uniform() ? p.a : p.a / taper.i(g.s[j], p.l), j);
}

}  // namespace detail

void ClosedLoop::assemble_open(std::vector<Trip>& t, const PlantCoefficients& tp, SparseMatrix& Mopen,
                               Eigen::MatrixXd& By, Eigen::VectorXd& Btau) const {
  const PlantCoefficients& p = spec_.plant;  // the model; tp: the plant simulated
  const StateLayout L = layout();
  const int n = L.n, N = n - 1, S = L.size();
  const double h = grid_.h;
  const Taper& tap = spec_.taper;
  const double e0 = tap.e(0.0, p.l), eN = tap.e(p.l, p.l);  // the stiffness on q_s at the ends
  for (int j = 0; j < n; ++j) {
    t.emplace_back(L.q() + j, L.v() + j, 1.0);
    t.emplace_back(L.q_hat() + j, L.v_hat() + j, 1.0);
  }
  detail::add_plant_rows(t, grid_, tp, truth_taper_, L.v(), L.q(), L.v());
  detail::add_plant_rows(t, grid_, p, design_taper_, L.v_hat(), L.q_hat(), L.v_hat());
  if (spec_.viscosity > 0.0) {  // eta sqrt(a) h^2 Delta_h q_t
    const double eta = spec_.viscosity * std::sqrt(p.a) * h * h;
    add_neumann_laplacian(t, grid_, eta, L.v(), L.v());
    add_neumann_laplacian(t, grid_, eta, L.v_hat(), L.v_hat());
  }
  // Observer injection G (y - C q^), G = [g0, gN], with the Robin terms of k00, k01 (in the fluxes
  // e q^_s at the ends).
  By = Eigen::MatrixXd::Zero(S, 2);
  for (int j = 0; j < n; ++j) {
    By(L.v_hat() + j, 0) = k10_(grid_.s[j]);
    By(L.v_hat() + j, 1) = k11_(grid_.s[j]);
  }
  const double flux0 = detail::boundary_flux(grid_, p, tap, 0),
               fluxN = detail::boundary_flux(grid_, p, tap, N);
  By(L.v_hat() + 0, 0) -= flux0 * e0 * k00_;
  By(L.v_hat() + N, 1) += fluxN * eN * k01_;
  if (spec_.observer.damping > 0.0) {  // c_o (v(l) - v^(l)) in the Robin condition at l
    const double g = fluxN * eN * spec_.observer.damping;
    t.emplace_back(L.v_hat() + N, L.v() + N, g);
    t.emplace_back(L.v_hat() + N, L.v_hat() + N, -g);
  }
  for (int j = 0; j < n; ++j) {
    t.emplace_back(L.v_hat() + j, L.q_hat() + 0, -By(L.v_hat() + j, 0));
    t.emplace_back(L.v_hat() + j, L.q_hat() + N, -By(L.v_hat() + j, 1));
  }
  Btau = Eigen::VectorXd::Zero(S);  // the flux e q_s(l) = d tau
  Btau(L.v() + N) = detail::boundary_flux(grid_, tp, tap, N) * tp.d;
  Btau(L.v_hat() + N) = fluxN * p.d;
  Mopen.resize(S, S);
  Mopen.setFromTriplets(t.begin(), t.end());
  Mopen.makeCompressed();
}

void ClosedLoop::assemble_closed(std::vector<Trip> t, const Eigen::MatrixXd& By, const Eigen::VectorXd& Btau,
                                 SparseMatrix& M) const {
  const StateLayout L = layout();
  const int n = L.n, N = n - 1, S = L.size();
  for (int j = 0; j < n; ++j) {  // B_y C: the sensors read q(0), q(l)
    t.emplace_back(L.v_hat() + j, L.q() + 0, By(L.v_hat() + j, 0));
    t.emplace_back(L.v_hat() + j, L.q() + N, By(L.v_hat() + j, 1));
  }
  Eigen::RowVectorXd K = feedback_.Kx;
  K(L.q() + 0) += feedback_.Ky(0);
  K(L.q() + N) += feedback_.Ky(1);
  for (int col = 0; col < S; ++col) {
    if (K(col) == 0.0) continue;
    t.emplace_back(L.v() + N, col, Btau(L.v() + N) * K(col));
    t.emplace_back(L.v_hat() + N, col, Btau(L.v_hat() + N) * K(col));
  }
  M.resize(S, S);
  M.setFromTriplets(t.begin(), t.end());
  M.makeCompressed();
}

Eigen::VectorXd ClosedLoop::initial_state() const {
  const int n = nodes();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(size());
  for (int j = 0; j < n; ++j) {
    x(j) = spec_.initial_shape ? spec_.initial_shape(grid_.s[j]) : 0.0;
    x(n + j) = spec_.initial_guess ? spec_.initial_guess(grid_.s[j]) : 0.0;
  }
  return x;
}

double ClosedLoop::norm(const Eigen::Ref<const Eigen::VectorXd>& v) const { return grid_.norm(v); }

double ClosedLoop::law_torque(const Eigen::Ref<const Eigen::VectorXd>& x, double y0, double yl) const {
  const double tau = feedback_.Kx.dot(x) + feedback_.Ky(0) * y0 + feedback_.Ky(1) * yl + feedback_.tau0;
  return std::clamp(tau, -spec_.tau_max, spec_.tau_max);
}

LawReading LawReading::of(double t, const SegmentReading& y, const Eigen::VectorXd& x, int nodes) {
  const StateLayout L{nodes};
  return {t, y, x.data() + L.q_hat(), nodes, x.data() + L.v_hat(), x.data() + L.q(), x.data() + L.v()};
}

UserLaw ClosedLoop::builtin_law() const {
  if (!ok()) throw std::logic_error("ClosedLoop::builtin_law: " + message_);
  return [f = feedback_, n = nodes()](const LawReading& r) {
    const StateLayout L{n};
    double tau = f.Ky(0) * r.y.y0 + f.Ky(1) * r.y.yl + f.tau0;
    const std::pair<int, const double*> blocks[] = {
        {L.q(), r.state}, {L.q_hat(), r.estimate}, {L.v(), r.rate}, {L.v_hat(), r.estimate_rate}};
    for (const auto& [offset, values] : blocks) {
      const auto k = f.Kx.segment(offset, n);
      if (k.isZero(0.0)) continue;
      if (values == nullptr)
        throw std::invalid_argument("the built-in law needs the reading's " +
                                    std::string(offset == L.q()       ? "state"
                                                : offset == L.v()     ? "rate"
                                                : offset == L.q_hat() ? "estimate"
                                                                      : "estimate_rate"));
      if (r.nodes != n)
        throw std::invalid_argument("the built-in law: the reading has " + std::to_string(r.nodes) +
                                    " nodes, the loop " + std::to_string(n));
      tau += k.dot(Eigen::Map<const Eigen::VectorXd>(values, n));
    }
    return tau;
  };
}

namespace {
SpectrumResult closed_loop_spectrum_at(const ClosedLoop& loop) {
  const auto t0 = detail::Clock::now();
  SpectrumResult r;
  r.discretisation = Discretisation::finite_difference;
  r.N = loop.spec().N;
  Eigen::VectorXcd values;
  if (!detail::dense_eigenvalues(Eigen::MatrixXd(loop.matrix()), r, values)) return r;
  r.eigenvalues.assign(values.data(), values.data() + values.size());
  detail::finish_spectrum(r, t0);
  return r;
}
}  // namespace

SpectrumResult closed_loop_spectrum(const ClosedLoop& loop, const SpectrumCheck& check) {
  if (!loop.ok()) throw std::invalid_argument("closed_loop_spectrum: " + loop.message());
  rule_of<SpectrumCheck>("modes").check("spectrum check modes", check.modes);
  check.validate("check");
  SpectrumResult r = closed_loop_spectrum_at(loop);
  if (!r.ok() || check.modes == 0) return r;
  SegmentSpec coarse = loop.spec();
  coarse.N = loop.spec().N / 2;
  const bool coarse_exists =
      coarse.N >= rule_of<SegmentSpec>("N").lo &&
      (coarse.space != SpaceScheme::spectral || coarse.N >= SpaceGrid::degree_range.lo);
  if (!coarse_exists) {
    mark_unverified(r, check, member_name<SegmentSpec>("N"), coarse.N);
    return r;
  }
  const ClosedLoop cl(coarse);
  if (!cl.ok()) {
    mark_unverified(r, check, member_name<SegmentSpec>("N"), coarse.N);
    return r;
  }
  const SpectrumResult c = closed_loop_spectrum_at(cl);
  apply_spectrum_check(r, c, check, loop.spec().space == SpaceScheme::finite_difference,
                       member_name<SegmentSpec>("N"));
  r.wall_time_s += c.wall_time_s;
  return r;
}

std::vector<std::complex<double>> closed_loop_target(const SegmentSpec& spec, int modes) {
  const auto& p = spec.plant;
  double a = p.a, l = p.l;
  if (!spec.taper.is_uniform()) {  // the targets live in the travel-time coordinate (MATH.md §12)
    const LiouvilleMap map = liouville_map(p, spec.taper);
    a = 1.0;
    l = map.L;
  }
  auto v = target_spectrum(a, p.b, spec.observer.cbar, l, modes);
  auto c = target_spectrum(a, p.b, spec.controller.cbar, l, modes);
  v.insert(v.end(), c.begin(), c.end());
  return slowest_modes(v, -1);
}

double detail::target_decay(const SegmentSpec& spec) {
  double slowest = -std::numeric_limits<double>::infinity();
  for (const auto& z : closed_loop_target(spec, 4)) slowest = std::max(slowest, z.real());
  return -slowest;
}

void SimulationOptions::validate(const std::string& prefix) const {
  check_fields(*this, fields(), prefix);
  if (dt > t_end)
    throw FieldError(field_name(prefix, "dt"), "must be <= " + field_name(prefix, "t_end"));
  for (double ts : shape_times)
    if (!(ts >= 0.0 && ts <= t_end)) throw FieldError(field_name(prefix, "shape_times"), "must lie in [0, t_end]");
}

std::vector<std::pair<double, double>> backbone(const std::vector<std::vector<double>>& profiles,
                                                const std::vector<double>& lengths) {
  if (profiles.size() != lengths.size()) throw std::invalid_argument("backbone: one length per segment");
  std::vector<std::pair<double, double>> pts{{0.0, 0.0}};
  double base = 0.0, X = 0.0, Y = 0.0;
  for (std::size_t i = 0; i < profiles.size(); ++i) {
    const auto& q = profiles[i];
    if (q.size() < 2) throw std::invalid_argument("backbone: a profile needs at least two nodes");
    const double h = lengths[i] / (q.size() - 1);
    for (std::size_t j = 1; j < q.size(); ++j) {
      const double th0 = base + q[j - 1], th1 = base + q[j];
      X += 0.5 * h * (std::cos(th0) + std::cos(th1));
      Y += 0.5 * h * (std::sin(th0) + std::sin(th1));
      pts.emplace_back(X, Y);
    }
    base += q.back();
  }
  return pts;
}

}  // namespace hyperarm

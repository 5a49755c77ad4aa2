// A segment's plant as the rod (rod_plant.hpp).
#include "rod_plant.hpp"

#include <algorithm>
#include <cmath>

namespace hyperarm::detail {

namespace {

bool plant_row(const StateLayout& L, Eigen::Index r) {
  return r < L.q_hat() || (r >= L.v() && r < L.v_hat());
}

SparseMatrix observer_rows(const ClosedLoop& loop) {
  const SparseMatrix& M = loop.open_matrix();
  const StateLayout L = loop.layout();
  std::vector<Eigen::Triplet<double>> t;
  for (int k = 0; k < M.outerSize(); ++k)
    for (SparseMatrix::InnerIterator it(M, k); it; ++it)
      if (!plant_row(L, it.row()))
        t.emplace_back(static_cast<int>(it.row()), static_cast<int>(it.col()), it.value());
  SparseMatrix A(M.rows(), M.cols());
  A.setFromTriplets(t.begin(), t.end());
  return A;
}

}  // namespace

RodPlant::RodPlant(const ClosedLoop& loop, const PlantCoefficients& truth)
    : shared_([&] {
        const SegmentSpec& sp = loop.spec();
        auto s = std::make_shared<Shared>(Rod(rod_parameters(truth, sp.rod, sp.taper)));
        s->observer = observer_rows(loop);
        s->layout = loop.layout();
        s->By = loop.input_y();
        s->Btau = loop.input_tau();
        s->bias = loop.bias();
        for (Eigen::Index r = 0; r < s->By.rows(); ++r)
          if (plant_row(s->layout, r)) s->By.row(r).setZero(), s->Btau(r) = 0.0, s->bias(r) = 0.0;
        s->actuator = sp.rod.actuator;
        s->grid = loop.grid();
        // Points 0, h/2, 3h/2, ..., l - h/2, l: point k + 1 is element k's middle.
        const int N = s->rod.elements();
        const double h = s->rod.h(), l = s->rod.parameters().l;
        for (double sj : s->grid) {
          const int lo = std::min(static_cast<int>(std::floor(std::clamp(sj / h + 0.5, 0.0, N + 1.0))), N);
          const double left = lo == 0 ? 0.0 : (lo - 0.5) * h, right = lo == N ? l : (lo + 0.5) * h;
          s->lower.push_back(lo);
          s->weight.push_back(std::clamp((sj - left) / (right - left), 0.0, 1.0));
        }
        return std::shared_ptr<const Shared>(std::move(s));
      }()),
      stepper_(shared_->rod),
      x_(shared_->rod.straight()) {}

RodPlant::RodPlant(const RodPlant& other)
    : shared_(other.shared_), stepper_(shared_->rod), x_(other.x_), input_(other.input_) {}

void RodPlant::reset(const std::function<double(double)>& theta) {
  x_ = theta ? rod().from_angles(theta) : rod().straight();
  input_ = RodInput{};
}

void RodPlant::reset(const std::vector<double>& nodal) {
  const std::vector<double>& s = shared_->grid;
  reset([&](double at) {
    const auto hi = std::upper_bound(s.begin(), s.end(), at);
    if (hi == s.begin()) return nodal.front();
    if (hi == s.end()) return nodal.back();
    const auto j = static_cast<std::size_t>(hi - s.begin());
    const double w = (at - s[j - 1]) / (s[j] - s[j - 1]);
    return (1.0 - w) * nodal[j - 1] + w * nodal[j];
  });
}

CableTensions RodPlant::set_torque(double tau) {
  if (shared_->actuator == RodActuator::cables) {
    const CableTensions c = allocate_cables(rod().parameters(), tau);
    input_ = RodInput(0.0, c.a, c.b);
    return c;
  }
  input_ = RodInput(tau);
  return CableTensions{.couple = tau};
}

SegmentReading RodPlant::reading() const {
  return {rod().base_angle(x_), rod().tip_angle(x_, input_), x_.v(Rod::angle_index(rod().elements() - 1))};
}

std::string RodPlant::advance(double dt, int substeps) {
  for (int i = 0; i < substeps; ++i) {
    const RodStepResult s = stepper_.step(x_, dt / substeps, input_);
    if (!s.ok()) return "the rod's step failed at t = " + format_number(x_.t) + ": " + s.message;
  }
  return "";
}

void RodPlant::sample(Eigen::VectorXd& x) const {
  const Rod& r = rod();
  const int N = r.elements();
  const bool clamped = r.parameters().base == RodBase::clamped;
  const auto angle = [&](int k) {
    if (k == 0) return r.base_angle(x_);
    if (k == N + 1) return r.tip_angle(x_, input_);
    return x_.u(Rod::angle_index(k - 1));
  };
  const auto rate = [&](int k) {
    if (k == 0) return clamped ? 0.0 : x_.v(Rod::angle_index(0));
    return x_.v(Rod::angle_index(std::min(k, N) - 1));
  };
  const StateLayout L = shared_->layout;
  for (std::size_t j = 0; j < shared_->lower.size(); ++j) {
    const int k = shared_->lower[j];
    const double w = shared_->weight[j];
    x(L.q() + static_cast<Eigen::Index>(j)) = (1.0 - w) * angle(k) + w * angle(k + 1);
    x(L.v() + static_cast<Eigen::Index>(j)) = (1.0 - w) * rate(k) + w * rate(k + 1);
  }
}

double RodPlant::largest_angle() const {
  double m = 0.0;
  for (int e = 0; e < rod().elements(); ++e) m = std::max(m, std::abs(x_.u(Rod::angle_index(e))));
  return m;
}

}  // namespace hyperarm::detail

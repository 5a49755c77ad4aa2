// A segment's plant as the rod (SegmentSpec::rod.model = rod): the rod, its stepper and state, its
// angles at the grid's nodes, its input from a torque, and the observer's part of the open loop
// (the loop's rows with the plant's emptied: the plant's block is what the rod's sample puts
// there, held over a step). simulate() (rod_loop.cpp) and ArmSimulation (arm.cpp) step it.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>
#include <vector>

#include "hyperarm/closed_loop.hpp"
#include "hyperarm/rod.hpp"

namespace hyperarm::detail {

class RodPlant {
 public:
  /// The rod whose design model is `truth`, as loop's plant (loop.spec().rod). Throws FieldError
  /// as rod_parameters.
  RodPlant(const ClosedLoop& loop, const PlantCoefficients& truth);
  /// A copy with its own stepper and state (the rod and the matrices shared).
  RodPlant(const RodPlant& other);
  RodPlant& operator=(const RodPlant&) = delete;

  [[nodiscard]] const Rod& rod() const { return shared_->rod; }
  [[nodiscard]] const RodState& state() const { return x_; }
  [[nodiscard]] const RodInput& input() const { return input_; }
  /// The open loop's observer rows, and B_y, B_tau without the plant's rows.
  [[nodiscard]] const SparseMatrix& observer_matrix() const { return shared_->observer; }
  /// B_y y + B_tau tau on the observer's rows, with the observer's constant forcing (ClosedLoop::bias).
  [[nodiscard]] Eigen::VectorXd observer_forcing(double y0, double yl, double tau) const {
    return shared_->By.col(0) * y0 + shared_->By.col(1) * yl + shared_->Btau * tau + shared_->bias;
  }

  /// At rest with the angles theta(s) (empty: straight), no input.
  void reset(const std::function<double(double)>& theta);
  /// At rest with the angles given at the grid's nodes (linear between them).
  void reset(const std::vector<double>& nodal);
  /// The torque as the rod's input (a couple, or the cables' allocation); the allocation's flags.
  CableTensions set_torque(double tau);
  /// The noise-free readings: the end angles (the tip's with the input held) and the tip's rate.
  [[nodiscard]] SegmentReading reading() const;
  /// `substeps` steps of dt / substeps with the input held; the failure's message ("" on success).
  std::string advance(double dt, int substeps);
  /// The rod's angle and rate at the grid's nodes into x's plant blocks (q, q_t).
  void sample(Eigen::VectorXd& x) const;
  /// The largest |angle| of the rod's elements.
  [[nodiscard]] double largest_angle() const;

 private:
  struct Shared {
    explicit Shared(Rod r) : rod(std::move(r)) {}
    Rod rod;
    SparseMatrix observer;
    Eigen::MatrixXd By;
    Eigen::VectorXd Btau, bias;
    StateLayout layout;
    RodActuator actuator = RodActuator::couple;
    std::vector<double> grid;
    std::vector<int> lower;      // a node's interval among 0, the elements' middles, l
    std::vector<double> weight;  // and its weight on the interval's right end
  };
  std::shared_ptr<const Shared> shared_;
  RodStepper stepper_;
  RodState x_;
  RodInput input_;
};

}  // namespace hyperarm::detail

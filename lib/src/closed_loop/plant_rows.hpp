// Internal: the plant's rows of a semi-discrete loop, written once for the closed loop and the plant
// simulator (uniform or tapered, MATH.md §1, §12).
#pragma once

#include <Eigen/Sparse>
#include <functional>
#include <vector>

#include "hyperarm/grid.hpp"
#include "hyperarm/integrate.hpp"
#include "hyperarm/plant.hpp"
#include "hyperarm/taper.hpp"

namespace hyperarm::detail {

// The rows of q_tt = (a/i)(e q_s)_s + b q_t + c (r/i) q at the grid's nodes (rows row_v + j; q at
// col_q + j, q_t at col_v + j), the ends' fluxes left to the boundary terms. The uniform segment's
// rows are the Neumann Laplacian's exactly.
void add_plant_rows(std::vector<Eigen::Triplet<double>>& t, const SpaceGrid& g, const PlantCoefficients& p,
                    const Taper& taper, int row_v, int col_q, int col_v);
// The factor of a flux F at the end j (0 or N) in its node's row: (a / i_j) / w_j, so that
// e q_s(l) = d tau enters as boundary_flux(...) * d * tau and q_s(0) = g0 as -boundary_flux(...) * e_0 * g0.
double boundary_flux(const SpaceGrid& g, const PlantCoefficients& p, const Taper& taper, int j);

}  // namespace hyperarm::detail

namespace hyperarm {
class ClosedLoop;
struct SegmentSpec;
}

namespace hyperarm::detail {

// One Crank–Nicolson step with a state-dependent forcing: `start` at t, end_forcing(x) at t + dt found
// by fixed-point iteration from end_forcing(x(t)), each sweep one solve with the stepper's factored
// matrix; false when 50 sweeps do not reach rounding.
bool trapezoid_step(TimeStepper& stepper, double t, const Eigen::VectorXd& start,
                    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& end_forcing, Eigen::VectorXd& x);

// The design's decay rate: -max Re of its closed-loop targets (closed_loop_target).
double target_decay(const SegmentSpec& spec);

// One Crank–Nicolson step of x' = M x + f + loop.load(x) (the sine-Gordon plant, MATH.md §15) with the
// stepper of M (the loop's matrix, or its open matrix with the inputs in f); false when the load's
// iteration does not converge.
bool load_step(TimeStepper& stepper, const ClosedLoop& loop, double t, const Eigen::VectorXd& f,
               Eigen::VectorXd& x);

}  // namespace hyperarm::detail

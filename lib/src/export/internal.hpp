// What the export's files share (discrete.cpp, check.cpp): the blocks of the loop's state and
// matrices, the discretisation for held inputs, the observer's input matrix.
#pragma once

#include <Eigen/Dense>
#include <complex>
#include <optional>
#include <string>
#include <vector>

#include "hyperarm/export.hpp"

namespace hyperarm::export_detail {

/// Rows and columns of the observer's (q^, q^_t) or the plant's (q, q_t) in the loop's state.
std::vector<int> block_indices(const StateLayout& L, bool observer);
/// M's rows `rows` and columns `cols`.
Eigen::MatrixXd submatrix(const Eigen::MatrixXd& M, const std::vector<int>& rows,
                          const std::vector<int>& cols);
/// x' = M x + G u with u held over T: x_{k+1} = Phi x_k + Gamma u_k (ZOH exactly, or Tustin).
/// False when Phi or Gamma is not finite (e^{M T} overflows: the plant grows past double's range
/// over one period), and then they are not to be read.
[[nodiscard]] bool discretise(const Eigen::MatrixXd& M, const Eigen::MatrixXd& G, double T,
                              Discretization method, Eigen::MatrixXd& Phi, Eigen::MatrixXd& Gamma);
/// int_0^T e^{M (T - s)} G s / T ds: the response at T to inputs rising linearly from 0 to 1.
Eigen::MatrixXd ramp_response(const Eigen::MatrixXd& M, const Eigen::MatrixXd& G, double T);
/// The observer's inputs (y0, yl[, dyl/dt], tau) at the observer's rows `o` (the plant's `p`):
/// B_y's and B_tau's rows, and the tip rate's column of the open matrix where it is injected.
Eigen::MatrixXd observer_inputs(const ClosedLoop& loop, const Eigen::MatrixXd& Mopen,
                                const std::vector<int>& o, const std::vector<int>& p, bool rate);
/// The loop whose observer is exported: `loop`, or its design on the spectral Galerkin grid of
/// degree o.degree (built into `storage`).
const ClosedLoop& exported_loop(const ClosedLoop& loop, const ExportOptions& o,
                                std::optional<ClosedLoop>& storage);
/// export_controller's design at full order in the observer's own states (q^, q^_t at the nodes, less
/// their equilibrium; with foh, then the last readings), not its modes: designs on one grid then share
/// their states' meaning, so that their matrices can be interpolated (a scheduled controller).
DiscreteController export_nodal(const ClosedLoop& loop, const ExportOptions& options);
/// generate_c's check of a name: a C identifier, not a keyword, main or a reserved one.
void check_name(const std::string& name);
/// v with three significant digits, as the checks' shortfall clauses print them.
std::string three_digits(double v);
/// The eigenvalues of M by real part, largest first (then by imaginary part); throws
/// std::runtime_error naming `what` when they do not converge.
Eigen::VectorXcd eigenvalues_by_real_part(const Eigen::MatrixXd& M, const std::string& what);
/// A literal of the precision's type, exact to its digits.
std::string literal(double v, Precision p);
/// The plant's block of a loop's open matrix, M (the rows and columns block_indices(L, false)),
/// and the torque's column b at those rows.
struct PlantBlock {
  Eigen::MatrixXd M, b;
};
PlantBlock plant_block(const ClosedLoop& plant);
/// The sensors' readings of the plant's block (q, q_t at the nodes): y0, yl[, dyl/dt].
Eigen::MatrixXd sensor_rows(const StateLayout& L, int inputs);
/// The spectral radius of the sampled loop: the plant's x_{k+1} = Phi x_k + Gamma tau_k read by
/// the sensors Cp (c.inputs() rows), closed by c (with its delay); NaN when it is not finite.
double radius_of(const Eigen::MatrixXd& Phi, const Eigen::MatrixXd& Gamma, const Eigen::MatrixXd& Cp,
                 const DiscreteController& c);

/// A loop's plant block in real modal form, M = V D V^{-1}, D with 1 x 1 blocks and 2 x 2 blocks
/// [[s, w], [-w, s]] (lambda = s + i w; Eigen's pseudo-eigendecomposition), for sampling the loop at
/// many periods: e^{D T} and int_0^T e^{D t} dt blockwise in closed form instead of an exponential
/// of M at each period. The radius in these coordinates is the same (a similarity).
struct ModalPlant {
  Eigen::MatrixXd D;       ///< the block-diagonal pseudo-eigenvalue matrix
  Eigen::MatrixXd Vinv_b;  ///< V^{-1} b (the torque's column)
  Eigen::MatrixXd Cp_V;    ///< the sensors' rows y0, yl, dyl/dt times V
  /// The same in complex modal coordinates (M = U diag(lambda) U^{-1}): lambda, U^{-1} b, Cp U.
  Eigen::VectorXcd lambda, b;
  Eigen::MatrixXcd C;
};
/// The plant block of `plant` in modal form; empty when V is not well conditioned (reciprocal
/// condition below 1e-9, or M V - V D above 1e-10 of |M| |V|): the exponential is used then.
std::optional<ModalPlant> modal_plant(const ClosedLoop& plant);
/// (e^z - 1) / z, by its series where z is small (no cancellation): a mode's share of the held
/// input's response over a period, Gamma_i = T phi1(lambda_i T) (V^{-1} b)_i.
std::complex<double> phi1(std::complex<double> z);
/// sampled_radius(plant, c, &plant) for c.options.sample_period, on the modal form: the loop's
/// eigenvalues by loop_eigenvalues, or where that declines, a dense solve.
double sampled_radius(const ModalPlant& plant, const DiscreteController& c);
/// The eigenvalues of the sampled loop (the matrix radius_of builds) as the roots of its
/// characteristic function, which the plant's modal form and the rank of the coupling (one torque,
/// c.inputs() sensors) make O(np + nz) to evaluate: Ehrlich-Aberth iteration from the open loop's
/// poles, then trace(F) and trace(F^2) checked against the sums of the roots and their squares
/// (to 1e-10). Empty when it does not converge, a check fails, or the controller's block is near
/// defective (then the dense solve is used).
std::optional<Eigen::VectorXcd> loop_eigenvalues(const ModalPlant& plant, const DiscreteController& c);

}  // namespace hyperarm::export_detail

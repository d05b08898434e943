#pragma once
// KKT residuals of any solution of any problem, recomputed from the problem data alone
// (docs/formulation.md, Sec. 2.4). Every figure is an infinity norm.

#include "zmpc/model/problem.hpp"
#include "zmpc/model/solution.hpp"

namespace zmpc {

struct KktResiduals {
  double stationarity = 0.0;     ///< |grad f + E^T lambda - R mu|, eq. (2.5)
  double dynamics = 0.0;         ///< |A x_{k-1} + B u_{k-1} - x_k|, eq. (2.4)
  double bound_violation = 0.0;  ///< how far R^T z leaves [zmp_min, zmp_max]
  double complementarity = 0.0;  ///< |mu * distance to the bound that its sign names|
  /// The same, divided by the magnitude of the terms they sum (max(1, |A|^T |lambda|, ...),
  /// a componentwise backward error), so that one tolerance fits problems of any scaling.
  double stationarity_relative = 0.0;
  double dynamics_relative = 0.0;
  /// |mu| * distance / max(1, |mu|): the distance to the bound, for multipliers above 1.
  double complementarity_relative = 0.0;
  /// The largest of the relative stationarity, dynamics and complementarity residuals and
  /// the bound violation (in metres).
  double max_relative() const;
};

/// Infinite figures when the solution's sizes do not match the problem, or when a sample's
/// footstep share indexes a variable the problem does not have (index >= footstep_count()).
KktResiduals compute_kkt_residuals(const Problem& problem, const Solution& solution);
/// The same with other weights than problem.weights (a solver checking the regularised
/// problem it actually solved).
KktResiduals compute_kkt_residuals(const Problem& problem, const Solution& solution,
                                   const Weights& weights);
/// The objective f of eq. (2.1) (with (7.1) for footstep variables), constant term included;
/// NaN when the solution's sizes do not match the problem or a share's index is out of range.
double objective(const Problem& problem, const Solution& solution);
/// compute_kkt_residuals(problem, solution, weights) and objective(problem, solution) (with
/// problem.weights) in one pass over the samples, the same bits as the two calls for a solution
/// of the problem's sizes (NaN otherwise): a solver's self-check reads the solution once.
KktResiduals compute_kkt_residuals(const Problem& problem, const Solution& solution,
                                   const Weights& weights, double& objective);

}  // namespace zmpc

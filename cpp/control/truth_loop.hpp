// A camera-free evaluation loop for the controller: the nonlinear helicopter under the
// cascaded controller with perfect (truth) feedback of position, velocity, attitude, rates,
// height and heading. Used for gain tuning and acceptance checks of the controller alone;
// sim::ClosedLoop is the full loop with camera, vision and estimators.
#pragma once

#include <Eigen/Core>

#include "control/cascaded.hpp"
#include "model/helicopter.hpp"

namespace snaphover {

struct TruthLoopSettings {
  Eigen::Vector3d target_ned = Eigen::Vector3d(0.0, 0.0, -1.0);  ///< position reference, m (NED)
  double yaw_target = 0.0;       ///< heading reference, rad
  double outer_period = 0.02;    ///< outer-loop period, s (a whole number of dynamics steps)
  void validate(double dt) const;
};

/// Advances `heli` by n steps under `controller` with truth feedback. The outer loop runs at
/// the first step and then every outer_period; the inner loop every step. `winds` is n rows
/// of NED wind (m/s, row stride wind_stride doubles) or null for still air. `history` (may be
/// null) receives n + 1 rows of Helicopter::record (the initial state first). Returns the
/// number of steps done (< n if the state stopped being finite).
int run_truth_feedback(Helicopter& heli, CascadedController& controller, const TruthLoopSettings& settings,
                       int n, const double* winds, std::ptrdiff_t wind_stride, double* history);

}  // namespace snaphover

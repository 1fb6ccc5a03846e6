#include "control/truth_loop.hpp"

#include <cmath>

#include <Eigen/Geometry>

#include "common/check.hpp"

namespace snaphover {

void TruthLoopSettings::validate(double dt) const {
  for (int i = 0; i < 3; ++i) require_finite(target_ned[i], "TruthLoopSettings.target_ned");
  require_finite(yaw_target, "TruthLoopSettings.yaw_target");
  require_positive(outer_period, "TruthLoopSettings.outer_period");
  const double ratio = outer_period / dt;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 || std::round(ratio) < 1.0)
    fail("TruthLoopSettings.outer_period must be a whole number of dynamics steps (dt = ", dt, "), got ",
         outer_period);
}

int run_truth_feedback(Helicopter& heli, CascadedController& controller, const TruthLoopSettings& settings,
                       int n, const double* winds, std::ptrdiff_t wind_stride, double* history) {
  const double dt = heli.dt();
  settings.validate(dt);
  if (n < 0) fail("run_truth_feedback: n must be non-negative, got ", n);
  const int outer_steps = static_cast<int>(std::lround(settings.outer_period / dt));
  if (history) heli.record(history);
  for (int k = 0; k < n; ++k) {
    const HelicopterState s = heli.state();
    const Eigen::Matrix3d body_to_ned = (Eigen::AngleAxisd(s.euler[2], Eigen::Vector3d::UnitZ()) *
                                         Eigen::AngleAxisd(s.euler[1], Eigen::Vector3d::UnitY()) *
                                         Eigen::AngleAxisd(s.euler[0], Eigen::Vector3d::UnitX()))
                                            .toRotationMatrix();
    const Eigen::Vector3d velocity_ned = body_to_ned * s.velocity;
    if (k % outer_steps == 0) {
      const Eigen::Vector3d error = settings.target_ned - s.position;
      controller.update_outer(error.head<2>(), velocity_ned.head<2>(), s.euler[2], settings.outer_period);
    }
    // Height is up: h_ref - h = z - z_ref; climb rate = -z_dot.
    const double height_error = s.position[2] - settings.target_ned[2];
    const Controls command = controller.update_inner(s.euler, s.rates, height_error, -velocity_ned[2],
                                                     settings.yaw_target - s.euler[2], dt);
    const Eigen::Vector3d wind =
        winds ? Eigen::Vector3d(winds[k * wind_stride], winds[k * wind_stride + 1], winds[k * wind_stride + 2])
              : Eigen::Vector3d::Zero();
    const bool finite = heli.step(command, wind);
    if (history) heli.record(history + static_cast<std::ptrdiff_t>(k + 1) * kNumRecorded);
    if (!finite) return k + 1;
  }
  return n;
}

}  // namespace snaphover

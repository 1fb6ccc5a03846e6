#include "model/ground.hpp"

#include <Eigen/Geometry>  // cross
#include <algorithm>
#include <cmath>

namespace snaphover {

namespace {
// Skid point i (0..3) in body axes, m.
Eigen::Vector3d skid_point(const HelicopterParams& p, int i) {
  return Eigen::Vector3d((i & 1) ? p.skid_half_length : -p.skid_half_length,
                         (i & 2) ? p.skid_half_width : -p.skid_half_width, p.skid_height);
}
}  // namespace

double skid_reach(const HelicopterParams& p) {
  return std::sqrt(p.skid_half_length * p.skid_half_length + p.skid_half_width * p.skid_half_width +
                   p.skid_height * p.skid_height);
}

void add_ground_contact(const HelicopterParams& P, const ContinuousState& x, const Eigen::Matrix3d& R,
                        Eigen::Vector3d& force, Eigen::Vector3d& moment) {
  // Cheap exit in flight: no skid point can reach below the CG by more than its distance.
  if (x[kZ] + skid_reach(P) < 0.0) return;
  const Eigen::Vector3d vel(x[kU], x[kV], x[kW]), omega(x[kP], x[kQ], x[kR]);
  const double k = 0.25 * P.ground_stiffness, c = 0.25 * P.ground_damping, cf = 0.25 * P.ground_friction;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d r = skid_point(P, i);
    const double depth = x[kZ] + R.row(2).dot(r);  // NED z of the point: > 0 below ground
    if (depth <= 0.0) continue;
    const Eigen::Vector3d v_ned = R * (vel + omega.cross(r));
    const double normal = std::max(0.0, k * depth + c * v_ned[2]);
    Eigen::Vector3d f_ned(-cf * v_ned[0], -cf * v_ned[1], -normal);
    const double horizontal = std::sqrt(f_ned[0] * f_ned[0] + f_ned[1] * f_ned[1]);
    const double cap = P.ground_friction_coefficient * normal;
    if (horizontal > cap) {
      f_ned[0] *= cap / horizontal;
      f_ned[1] *= cap / horizontal;
    }
    const Eigen::Vector3d f_body = R.transpose() * f_ned;
    force += f_body;
    moment += r.cross(f_body);
  }
}

bool skids_on_ground(const HelicopterParams& p, const ContinuousState& x) {
  if (!p.ground_contact) return false;
  // A skid point at or below the ground plane.
  const double sphi = std::sin(x[kPhi]), cphi = std::cos(x[kPhi]);
  const double sth = std::sin(x[kTheta]), cth = std::cos(x[kTheta]);
  const Eigen::RowVector3d row2(-sth, sphi * cth, cphi * cth);  // last row of body -> NED
  for (int i = 0; i < 4; ++i)
    if (x[kZ] + row2.dot(skid_point(p, i)) >= 0.0) return true;
  return false;
}

HelicopterState resting_on_ground(const HelicopterParams& p) {
  HelicopterState s;
  const double sink = (p.ground_contact && p.ground_stiffness > 0.0) ? p.mass * p.gravity / p.ground_stiffness : 0.0;
  s.position_ned = Eigen::Vector3d(0.0, 0.0, -(p.skid_height - sink));
  s.servo.rotor_speed = std::max(0.0, p.rotor_speed_min);
  return s;
}

}  // namespace snaphover

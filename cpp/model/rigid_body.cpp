#include "model/rigid_body.hpp"

#include <cmath>

namespace snaphover {

void rigid_body_derivatives(const HelicopterParams& P, const ContinuousState& x, const Eigen::Matrix3d& R,
                            const Eigen::Vector3d& F, const Eigen::Vector3d& Mom, ContinuousState& xdot) {
  const double sphi = std::sin(x[kPhi]), cphi = std::cos(x[kPhi]);
  const double sth = std::sin(x[kTheta]), cth = std::cos(x[kTheta]);
  const Eigen::Vector3d vel(x[kU], x[kV], x[kW]);
  const double p = x[kP], q = x[kQ], r = x[kR];
  const double g = P.gravity, m = P.mass;
  xdot.segment<3>(kX) = R * vel;
  xdot[kU] = r * vel[1] - q * vel[2] - g * sth + F[0] / m;
  xdot[kV] = p * vel[2] - r * vel[0] + g * cth * sphi + F[1] / m;
  xdot[kW] = q * vel[0] - p * vel[1] + g * cth * cphi + F[2] / m;
  const double tth = sth / cth;
  xdot[kPhi] = p + (q * sphi + r * cphi) * tth;
  xdot[kTheta] = q * cphi - r * sphi;
  xdot[kPsi] = (q * sphi + r * cphi) / cth;
  xdot[kP] = ((P.iyy - P.izz) * q * r + Mom[0]) / P.ixx;
  xdot[kQ] = ((P.izz - P.ixx) * p * r + Mom[1]) / P.iyy;
  xdot[kR] = ((P.ixx - P.iyy) * p * q + Mom[2]) / P.izz;
}

}  // namespace snaphover

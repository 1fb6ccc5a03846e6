#include "model/rotor.hpp"

#include <algorithm>
#include <cmath>

namespace snaphover {

// The momentum/blade-element balance is written without divisions,
//   g(l) = 2 l sqrt(mu^2 + (l - mu_z)^2) - c0 - c1 (mu_z - l) = 0,
// so it stays smooth through hover. g(0) < 0 whenever the blades produce positive thrust at
// zero inflow and g grows without bound, so a root l > 0 is bracketed; if g(0) >= 0 (strong
// climb, windmill) there is no induced inflow and l = 0.
double solve_inflow(double mu, double mu_z, double c0, double c1, double guess) {
  auto g = [&](double l, double& slope) {
    const double d = l - mu_z;
    const double s = std::sqrt(mu * mu + d * d);
    slope = 2.0 * s + (s > 0.0 ? 2.0 * l * d / s : 0.0) + c1;
    return 2.0 * l * s - c0 - c1 * (mu_z - l);
  };
  const double g0 = -c0 - c1 * mu_z;
  if (!(g0 < 0.0)) return 0.0;
  // Fast path: Newton from the warm start. Quadratic convergence: once the step is below
  // 1e-9 relative, the remaining error is ~1e-18 relative.
  double l = (std::isfinite(guess) && guess > 0.0) ? guess : std::sqrt(std::max(c0, 1e-12) / 2.0);
  for (int i = 0; i < 6; ++i) {
    // g and g' with a single division: step = g / g' = g s / (s g').
    const double d = l - mu_z;
    const double s = std::sqrt(mu * mu + d * d);
    const double value = 2.0 * l * s - c0 - c1 * (mu_z - l);
    const double s_slope = 2.0 * s * s + 2.0 * l * d + c1 * s;
    if (!(s > 0.0) || !(s_slope > 0.0)) break;
    const double step = value * s / s_slope;
    const double next = l - step;
    if (!(next > 0.0)) break;
    l = next;
    if (std::abs(step) <= 1e-9 * l + 1e-15) return l;
  }
  // Safe path: bracket [0, hi] and Newton steps that stay inside it, else bisection.
  double lo = 0.0, hi = std::max(0.01, std::isfinite(l) ? std::abs(l) : 0.01);
  double slope;
  for (int i = 0; i < 80 && !(g(hi, slope) > 0.0); ++i) hi *= 2.0;
  l = 0.5 * (lo + hi);
  for (int i = 0; i < 200; ++i) {
    const double value = g(l, slope);
    if (value < 0.0) lo = l; else hi = l;
    double next = l - value / slope;
    if (!(slope > 0.0) || !(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - l) <= 1e-12 * next + 1e-16 || hi - lo <= 1e-15 * hi) return next;
    l = next;
  }
  return l;
}

CalmHover calm_hover(double a_sigma, double blade_pitch) {
  const double c0 = a_sigma * blade_pitch / 6.0, c1 = 0.25 * a_sigma;
  const double lambda0 = solve_inflow(0.0, 0.0, c0, c1, kInflowWarmStart);
  return {lambda0, c0 - c1 * lambda0};
}

MainRotor main_rotor(const HelicopterParams& P, const RotorConstants& k, const Eigen::Vector3d& air, double omega,
                     double p, double q, double a, double b, double d_lon, double d_lat, double& inflow) {
  MainRotor out;
  const double Rr = P.rotor_radius;
  const double tip_speed = omega * Rr;
  if (tip_speed > 1e-6) {
    const double mu = std::sqrt(air[0] * air[0] + air[1] * air[1]) / tip_speed;  // (hypot is slow)
    const double mu_z = air[2] / tip_speed;  // positive descending
    const double c0 = 0.5 * k.a_sigma * P.blade_pitch * (1.0 / 3.0 + 0.5 * mu * mu);
    const double c1 = 0.25 * k.a_sigma;
    const double lambda = solve_inflow(mu, mu_z, c0, c1, inflow);
    inflow = lambda;
    out.inflow = lambda;
    const double ct = c0 + c1 * (mu_z - lambda);
    out.thrust_coefficient = ct;
    const double dynamic = k.thrust_scale * omega * omega;  // rho pi R^2 (Omega R)^2
    out.thrust = ct * dynamic;
    const double cq = ct * (lambda - mu_z) + k.solidity * P.profile_drag / 8.0 * (1.0 + 7.0 / 3.0 * mu * mu);
    out.torque = cq * dynamic * Rr;
  }
  // Flapping (paper eq 1): a' = -q - a / tau_mr + Au u / tau_mr + Alon d_lon / tau_mr, and b alike.
  const double ct = out.thrust_coefficient;
  const double inv_tau = k.lock_number * omega / 16.0;
  const double au_over_tau = k.lock_number / (8.0 * Rr) * (8.0 * ct / k.a_sigma + std::sqrt(std::max(ct, 0.0) / 2.0));
  out.inv_flap_tau = inv_tau;
  out.blowback_per_tau = au_over_tau;
  out.flap_a_rate = -q - a * inv_tau + au_over_tau * air[0] + P.flap_lon_gain * inv_tau * d_lon;
  out.flap_b_rate = -p - b * inv_tau - au_over_tau * air[1] + P.flap_lat_gain * inv_tau * d_lat;
  return out;
}

void rotor_loads(const HelicopterParams& P, double thrust, double a, double b, double tail, double shaft,
                 Eigen::Vector3d& force, Eigen::Vector3d& moment) {
  const double sa = std::sin(a), ca = std::cos(a), sb = std::sin(b), cb = std::cos(b);
  force << -thrust * sa, thrust * sb + tail, -thrust * ca * cb;
  moment << P.hub_height * thrust * sb + P.hub_stiffness * b + P.tail_height * tail,
      P.hub_height * thrust * sa + P.hub_stiffness * a,
      shaft - P.tail_arm * tail;
}

}  // namespace snaphover

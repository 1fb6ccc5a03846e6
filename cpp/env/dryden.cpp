#include "env/dryden.hpp"

#include <algorithm>
#include <cmath>

#include "common/check.hpp"
#include "env/lti.hpp"

namespace snaphover {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFoot = 0.3048;           // m
constexpr double kMinHeightFt = 10.0;      // MIL-F-8785C: use 10 ft below 10 ft
constexpr double kMaxHeightFt = 1000.0;    // the low-altitude form holds up to 1000 ft
constexpr double kNoiseIntensity = kPi;    // unit one-sided PSD per rad/s
const double kSqrt3 = std::sqrt(3.0);      // sqrt is correctly rounded: the same everywhere

// x^(1/5) for x > 0 by Newton's method from basic operations only (std::pow is not required
// to round identically across C libraries; the Dryden exponents 0.4 and 1.2 are 2/5 and 6/5).
double fifth_root(double x) {
  double r = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double r2 = r * r;
    const double r4 = r2 * r2;
    r -= (r4 * r - x) / (5.0 * r4);
  }
  return r;
}

}  // namespace

void DrydenParams::validate() const {
  require_non_negative(w20, "DrydenParams.w20");
  require_non_negative(height, "DrydenParams.height");
  require_non_negative(airspeed, "DrydenParams.airspeed");
  for (int i = 0; i < 3; ++i) require_finite(mean_wind_ned[i], "DrydenParams.mean_wind_ned");
  if (height > kMaxHeightFt * kFoot)
    fail("DrydenParams.height must be at most ", kMaxHeightFt * kFoot,
         " m (the MIL-F-8785C low-altitude model holds up to 1000 ft), got ", height);
  if (!(std::max(airspeed, mean_wind_ned.norm()) > 0.0))
    fail("DrydenParams: the convection speed max(airspeed, |mean_wind_ned|) must be positive, got airspeed = ",
         airspeed, " and |mean_wind_ned| = ", mean_wind_ned.norm());
}

DrydenScales dryden_scales(const DrydenParams& params) {
  params.validate();
  DrydenScales s;
  const double h_ft = std::max(params.height / kFoot, kMinHeightFt);
  s.model_height = h_ft * kFoot;
  s.convection_speed = std::max(params.airspeed, params.mean_wind_ned.norm());
  const double base = 0.177 + 0.000823 * h_ft;
  const double root = fifth_root(base);
  const double base_pow_04 = root * root;  // base^0.4
  const double base_pow_12 = base * root;  // base^1.2
  const double l_w = h_ft * kFoot;
  const double l_uv = h_ft / base_pow_12 * kFoot;
  const double sigma_w = 0.1 * params.w20;
  const double sigma_uv = sigma_w / base_pow_04;
  s.sigma = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  s.scale_length = Eigen::Vector3d(l_uv, l_uv, l_w);
  s.time_constant = s.scale_length / s.convection_speed;
  const double north = params.mean_wind_ned.x(), east = params.mean_wind_ned.y();
  const double horizontal = std::sqrt(north * north + east * east);
  if (horizontal > 0.0) s.u_axis_ne = Eigen::Vector2d(north / horizontal, east / horizontal);
  return s;
}

Eigen::Vector3d dryden_psd(const DrydenScales& scales, double frequency_hz) {
  require_non_negative(frequency_hz, "frequency");
  const double omega = 2.0 * kPi * frequency_hz;
  const double v = scales.convection_speed;
  Eigen::Vector3d out;
  for (int axis = 0; axis < 3; ++axis) {
    const double l = scales.scale_length[axis];
    const double sigma2 = scales.sigma[axis] * scales.sigma[axis];
    const double x2 = (l * omega / v) * (l * omega / v);
    const double phi = axis == 0 ? sigma2 * (2.0 * l / (kPi * v)) / (1.0 + x2)
                                 : sigma2 * (l / (kPi * v)) * (1.0 + 3.0 * x2) / ((1.0 + x2) * (1.0 + x2));
    out[axis] = 2.0 * kPi * phi;  // per Hz
  }
  return out;
}

Dryden::Dryden(const DrydenParams& params, double dt)
    : params_(params), scales_(dryden_scales(params)), dt_(dt), rng_(params.seed) {
  require_positive(dt, "dt");
  const double v = scales_.convection_speed;

  // u: x' = (-x + n)/T, y = K x.
  {
    const double t = scales_.time_constant[0];
    Eigen::Matrix<double, 1, 1> a, b;
    a(0, 0) = -1.0 / t;
    b(0, 0) = 1.0 / t;
    const auto d = lti::discretize_van_loan<1>(a, b, kNoiseIntensity, dt);
    phi_u_ = d.phi(0, 0);
    noise_u_ = lti::noise_factor<1>(d.qd)(0, 0);
    stationary_u_ = std::sqrt(lti::stationary_covariance<1>(a, b, kNoiseIntensity)(0, 0));
    out_u_ = scales_.sigma[0] * std::sqrt(2.0 * scales_.scale_length[0] / (kPi * v));
  }
  // v, w: two equal lags in cascade.
  auto second_order = [&](int axis, Eigen::Matrix2d& phi, Eigen::Matrix2d& noise,
                          Eigen::Matrix2d& stationary, Eigen::RowVector2d& out) {
    const double t = scales_.time_constant[axis];
    Eigen::Matrix2d a;
    a << -1.0 / t, 0.0, 1.0 / t, -1.0 / t;
    const Eigen::Vector2d b(1.0 / t, 0.0);
    const auto d = lti::discretize_van_loan<2>(a, b, kNoiseIntensity, dt);
    phi = d.phi;
    noise = lti::noise_factor<2>(d.qd);
    stationary = lti::noise_factor<2>(lti::stationary_covariance<2>(a, b, kNoiseIntensity));
    const double k = scales_.sigma[axis] * std::sqrt(scales_.scale_length[axis] / (kPi * v));
    out = Eigen::RowVector2d(kSqrt3 * k, (1.0 - kSqrt3) * k);
  };
  second_order(1, phi_v_, noise_v_, stationary_v_, out_v_);
  second_order(2, phi_w_, noise_w_, stationary_w_, out_w_);
  for (const double c : {phi_u_, noise_u_, phi_v_.sum(), noise_v_.sum(), phi_w_.sum(), noise_w_.sum()})
    if (!std::isfinite(c)) fail("Dryden: discretisation failed for dt = ", dt, " (time constants ",
                                scales_.time_constant.transpose(), " s)");
  draw_initial_state();
}

void Dryden::draw_initial_state() {
  // Draw order (fixed, part of the stream): u, v1, v2, w1, w2.
  x_u_ = stationary_u_ * rng_.normal();
  const double v1 = rng_.normal(), v2 = rng_.normal();
  x_v_ = stationary_v_ * Eigen::Vector2d(v1, v2);
  const double w1 = rng_.normal(), w2 = rng_.normal();
  x_w_ = stationary_w_ * Eigen::Vector2d(w1, w2);
}

void Dryden::reset() {
  rng_.reseed(params_.seed);
  steps_ = 0;
  draw_initial_state();
}

Eigen::Vector3d Dryden::step_wind_axes() {
  const double nu = rng_.normal();
  x_u_ = phi_u_ * x_u_ + noise_u_ * nu;
  const double v1 = rng_.normal(), v2 = rng_.normal();
  x_v_ = (phi_v_ * x_v_ + noise_v_ * Eigen::Vector2d(v1, v2)).eval();
  const double w1 = rng_.normal(), w2 = rng_.normal();
  x_w_ = (phi_w_ * x_w_ + noise_w_ * Eigen::Vector2d(w1, w2)).eval();
  ++steps_;
  return gust_wind_axes();
}

Eigen::Vector3d Dryden::step() { return to_ned(step_wind_axes()); }

Eigen::Vector3d Dryden::gust_wind_axes() const {
  return Eigen::Vector3d(out_u_ * x_u_, out_v_.dot(x_v_), out_w_.dot(x_w_));
}

Eigen::Vector3d Dryden::gust_ned() const { return to_ned(gust_wind_axes()); }

Eigen::Vector3d Dryden::to_ned(const Eigen::Vector3d& g) const {
  const double c = scales_.u_axis_ne.x(), s = scales_.u_axis_ne.y();
  return Eigen::Vector3d(c * g.x() - s * g.y(), s * g.x() + c * g.y(), g.z());
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> Dryden::sample(Eigen::Index n, bool ned) {
  if (n < 0) fail("n must be non-negative, got ", n);
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) out.row(i) = (ned ? step() : step_wind_axes()).transpose();
  return out;
}

}  // namespace snaphover

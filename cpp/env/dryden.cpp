#include "env/dryden.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/check.hpp"
#include "env/lti.hpp"

namespace snaphover {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFoot = 0.3048;           // m
constexpr double kMaxHeightFt = 1000.0;    // the low-altitude form holds up to 1000 ft
constexpr double kNoiseIntensity = kPi;    // unit one-sided PSD per rad/s
const double kSqrt3 = std::sqrt(3.0);      // sqrt is correctly rounded: the same everywhere

// x^(1/n) for x > 0 by Newton's method from basic operations only (std::pow and std::cbrt are
// not required to round identically across C libraries). Starts within a factor 2 of the root.
double nth_root(double x, int n) {
  int exponent = 0;
  std::frexp(x, &exponent);
  double r = std::ldexp(1.0, exponent / n);
  for (int i = 0; i < 100; ++i) {
    double rn1 = 1.0;  // r^(n-1)
    for (int k = 1; k < n; ++k) rn1 *= r;
    r -= (rn1 * r - x) / (n * rn1);
  }
  return r;
}

// The continuous-time realisations (docs/model.md § Dryden turbulence), states scaled so that the
// noise input has unit gain: u and p one lag each; v and w the two-lag Dryden filter plus a third
// lag z of the unit-gain output y1, from which r_g and q_g are (y1 - z)/T = s/(1 + T s) y1.
struct ContinuousModel {
  Eigen::Matrix<double, 1, 1> a_u, b_u, a_p, b_p;
  Eigen::Matrix3d a_v, a_w;
  Eigen::Vector3d b_v, b_w;
  double c_u = 0.0, c_p = 0.0;
  Eigen::RowVector3d c_v, c_w, c_r, c_q;
};

Eigen::Matrix<double, 1, 1> scalar(double x) {
  Eigen::Matrix<double, 1, 1> m;
  m(0, 0) = x;
  return m;
}

void dryden_filter(double t, double t_rate, Eigen::Matrix3d& a, Eigen::Vector3d& b) {
  a << -1.0 / t, 0.0, 0.0,  //
      1.0 / t, -1.0 / t, 0.0,  //
      kSqrt3 / t_rate, (1.0 - kSqrt3) / t_rate, -1.0 / t_rate;
  b = Eigen::Vector3d(1.0 / t, 0.0, 0.0);
}

ContinuousModel continuous_model(const DrydenScales& s, double span) {
  ContinuousModel m;
  const double v = s.convection_speed;
  const Eigen::Vector3d& t = s.time_constant;
  const Eigen::Vector3d& tr = s.rate_time_constant;
  m.a_u = scalar(-1.0 / t[0]);
  m.b_u = scalar(1.0 / t[0]);
  m.c_u = s.sigma[0] * std::sqrt(2.0 * s.scale_length[0] / (kPi * v));
  dryden_filter(t[1], tr[2], m.a_v, m.b_v);
  dryden_filter(t[2], tr[1], m.a_w, m.b_w);
  const double k_v = s.sigma[1] * std::sqrt(s.scale_length[1] / (kPi * v));
  const double k_w = s.sigma[2] * std::sqrt(s.scale_length[2] / (kPi * v));
  const Eigen::RowVector3d y1(kSqrt3, 1.0 - kSqrt3, 0.0), derivative(kSqrt3, 1.0 - kSqrt3, -1.0);
  m.c_v = k_v * y1;
  m.c_w = k_w * y1;
  m.c_r = (-k_v / (v * tr[2])) * derivative;  // r_g = -(s/V)/(1 + 3b/(pi V) s) v_g
  m.c_q = (+k_w / (v * tr[1])) * derivative;  // q_g = +(s/V)/(1 + 4b/(pi V) s) w_g
  // H_p = sigma_w sqrt(0.8/V) (pi/(4b))^(1/6) / (L_w^(1/3) (1 + 4b/(pi V) s))
  m.a_p = scalar(-1.0 / tr[0]);
  m.b_p = scalar(1.0 / tr[0]);
  m.c_p = s.sigma[2] * std::sqrt(0.8 / v) * nth_root(kPi / (4.0 * span), 6) / nth_root(s.scale_length[2], 3);
  return m;
}

}  // namespace

const char* gust_convection_name(GustConvection c) { return c == GustConvection::Airspeed ? "airspeed" : "fixed"; }

GustConvection gust_convection_from_name(const char* name) {
  const std::string n(name);
  if (n == "fixed") return GustConvection::Fixed;
  if (n == "airspeed") return GustConvection::Airspeed;
  fail("gust convection must be 'fixed' or 'airspeed', got '", n, "'");
}

void DrydenParams::validate() const {
  require_non_negative(w20, "DrydenParams.w20");
  require_non_negative(height, "DrydenParams.height");
  require_non_negative(airspeed, "DrydenParams.airspeed");
  require_non_negative(min_model_height, "DrydenParams.min_model_height");
  if (min_model_height > kMaxHeightFt * kFoot)
    fail("DrydenParams.min_model_height must be at most ", kMaxHeightFt * kFoot, " m, got ", min_model_height);
  if (!(std::max(height, min_model_height) > 0.0))
    fail("DrydenParams: the model height max(height, min_model_height) must be positive (it is the vertical "
         "scale length L_w), got height = ", height, " and min_model_height = ", min_model_height);
  if (convection == GustConvection::Airspeed && (!(airspeed_floor > 0.0) || !(airspeed_floor <= 1000.0)))
    fail("DrydenParams.airspeed_floor must be in (0, 1000] m/s (the least convection speed), got ", airspeed_floor);
  for (int i = 0; i < 3; ++i) require_finite(mean_wind_ned[i], "DrydenParams.mean_wind_ned");
  if (!(span > 0.0) || !std::isfinite(span))
    fail("DrydenParams.span must be positive and finite (the vehicle's rotor diameter 2R, m), got ", span);
  if (height > kMaxHeightFt * kFoot)
    fail("DrydenParams.height must be at most ", kMaxHeightFt * kFoot,
         " m (the MIL-F-8785C low-altitude model holds up to 1000 ft), got ", height);
  if (convection == GustConvection::Fixed && !(std::max(airspeed, mean_wind_ned.norm()) > 0.0))
    fail("DrydenParams: the convection speed max(airspeed, |mean_wind_ned|) must be positive, got airspeed = ",
         airspeed, " and |mean_wind_ned| = ", mean_wind_ned.norm());
}

DrydenScales dryden_scales(const DrydenParams& params) {
  params.validate();
  DrydenScales s;
  const double h_ft = std::max(params.height, params.min_model_height) / kFoot;
  s.model_height = h_ft * kFoot;
  s.convection_speed = std::max(params.airspeed, params.mean_wind_ned.norm());
  const double base = 0.177 + 0.000823 * h_ft;
  const double root = nth_root(base, 5);
  const double base_pow_04 = root * root;  // base^0.4
  const double base_pow_12 = base * root;  // base^1.2
  const double l_w = h_ft * kFoot;
  const double l_uv = h_ft / base_pow_12 * kFoot;
  const double sigma_w = 0.1 * params.w20;
  const double sigma_uv = sigma_w / base_pow_04;
  s.sigma = Eigen::Vector3d(sigma_uv, sigma_uv, sigma_w);
  s.scale_length = Eigen::Vector3d(l_uv, l_uv, l_w);
  s.time_constant = s.scale_length / s.convection_speed;
  const double b = params.span;
  s.rate_time_constant = Eigen::Vector3d(4.0 * b, 4.0 * b, 3.0 * b) / (kPi * s.convection_speed);
  const double north = params.mean_wind_ned.x(), east = params.mean_wind_ned.y();
  const double horizontal = std::sqrt(north * north + east * east);
  if (horizontal > 0.0) s.u_axis_ne = Eigen::Vector2d(north / horizontal, east / horizontal);

  // Stationary standard deviations of the rotational gusts from the Lyapunov solution.
  const ContinuousModel m = continuous_model(s, b);
  const double var_p = m.c_p * m.c_p * lti::stationary_covariance<1>(m.a_p, m.b_p, kNoiseIntensity)(0, 0);
  const Eigen::Matrix3d p_v = lti::stationary_covariance<3>(m.a_v, m.b_v, kNoiseIntensity);
  const Eigen::Matrix3d p_w = lti::stationary_covariance<3>(m.a_w, m.b_w, kNoiseIntensity);
  s.sigma_rates = Eigen::Vector3d(std::sqrt(var_p), std::sqrt(std::max(0.0, (m.c_q * p_w * m.c_q.transpose())(0, 0))),
                                  std::sqrt(std::max(0.0, (m.c_r * p_v * m.c_r.transpose())(0, 0))));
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

Eigen::Vector3d dryden_rate_psd(const DrydenScales& scales, double frequency_hz) {
  const Eigen::Vector3d velocity = dryden_psd(scales, frequency_hz);  // per Hz
  const double omega = 2.0 * kPi * frequency_hz;
  const double v = scales.convection_speed;
  const double l_w = scales.scale_length[2];
  const Eigen::Vector3d& tr = scales.rate_time_constant;
  // 4 b = pi V tr[0]: (pi L_w/(4b))^(1/3) = (L_w/(V tr[0]))^(1/3)
  const double phi_p = scales.sigma[2] * scales.sigma[2] / (v * l_w) * 0.8 *
                       nth_root(l_w / (v * tr[0]), 3) / (1.0 + (tr[0] * omega) * (tr[0] * omega));
  const double gain = (omega / v) * (omega / v);
  return Eigen::Vector3d(2.0 * kPi * phi_p, gain / (1.0 + (tr[1] * omega) * (tr[1] * omega)) * velocity[2],
                         gain / (1.0 + (tr[2] * omega) * (tr[2] * omega)) * velocity[1]);
}

template <int N>
void Dryden::Filter<N>::start(Rng& rng) {
  Eigen::Matrix<double, N, 1> n;
  for (int i = 0; i < N; ++i) n(i) = rng.normal();
  x = stationary * n;
}

template <int N>
void Dryden::Filter<N>::advance(Rng& rng) {
  Eigen::Matrix<double, N, 1> n;
  for (int i = 0; i < N; ++i) n(i) = rng.normal();
  x = (phi * x + noise * n).eval();
}

namespace {
template <typename Filter, int N>
void discretize_into(Filter& f, const Eigen::Matrix<double, N, N>& a, const Eigen::Matrix<double, N, 1>& b,
                     double dt) {
  const auto d = lti::discretize<N>(a, b, kNoiseIntensity, dt);
  f.phi = d.phi;
  f.noise = lti::noise_factor<N>(d.qd);
  f.stationary = lti::noise_factor<N>(lti::stationary_covariance<N>(a, b, kNoiseIntensity));
  if (!f.phi.allFinite() || !f.noise.allFinite() || !f.stationary.allFinite())
    fail("Dryden: discretisation failed for dt = ", dt);
}
}  // namespace

Dryden::Dryden(const DrydenParams& params, double dt)
    : params_(params), scales_(dryden_scales(params)), dt_(dt), rng_(params.seed) {
  require_positive(dt, "dt");
  DrydenScales model = scales_;
  double step = dt;
  if (params_.convection == GustConvection::Airspeed) {
    // The filters in the distance travelled: the V = 1 m/s ones, stepped by V dt.
    DrydenParams unit = params_;
    unit.airspeed = 1.0;
    unit.mean_wind_ned.setZero();
    model = dryden_scales(unit);
    convection_speed_ = std::max(params_.airspeed, params_.airspeed_floor);
    step = convection_speed_ * dt;
  } else {
    convection_speed_ = scales_.convection_speed;
  }
  const ContinuousModel m = continuous_model(model, params_.span);
  a_u_ = m.a_u, b_u_ = m.b_u, a_p_ = m.a_p, b_p_ = m.b_p;
  a_v_ = m.a_v, b_v_ = m.b_v, a_w_ = m.a_w, b_w_ = m.b_w;
  discretize(step);
  out_u_ = m.c_u;
  out_p_ = m.c_p;
  out_v_ = m.c_v;
  out_w_ = m.c_w;
  out_r_ = m.c_r;
  out_q_ = m.c_q;
  draw_initial_state();
}

void Dryden::discretize(double step) {
  discretize_into<Filter<1>, 1>(u_, a_u_, b_u_, step);
  discretize_into<Filter<3>, 3>(v_, a_v_, b_v_, step);
  discretize_into<Filter<3>, 3>(w_, a_w_, b_w_, step);
  discretize_into<Filter<1>, 1>(p_, a_p_, b_p_, step);
}

void Dryden::set_convection_speed(double speed) {
  BusyGuard guard(busy_, "Dryden", "set_convection_speed()");
  if (params_.convection != GustConvection::Airspeed)
    fail("Dryden.set_convection_speed: the convection is 'fixed' (set convection = 'airspeed' to change it)");
  if (!(speed >= 0.0) || !(speed <= 1000.0)) fail("convection speed must be in [0, 1000] m/s, got ", speed);
  const double v = std::max(speed, params_.airspeed_floor);
  if (v == convection_speed_) return;
  convection_speed_ = v;
  discretize(v * dt_);  // the states keep their values: the same field, now crossed at v
}

// The draw order is part of the stream: u (1 normal), v (3), w (3), p (1).
void Dryden::draw_initial_state() {
  u_.start(rng_);
  v_.start(rng_);
  w_.start(rng_);
  p_.start(rng_);
}

void Dryden::reset() {
  BusyGuard guard(busy_, "Dryden", "reset()");
  rng_.reseed(params_.seed);
  steps_ = 0;
  draw_initial_state();
}

Eigen::Vector3d Dryden::advance() {
  u_.advance(rng_);
  v_.advance(rng_);
  w_.advance(rng_);
  p_.advance(rng_);
  ++steps_;
  return gust_unchecked();
}

Eigen::Vector3d Dryden::step_wind_axes() {
  BusyGuard guard(busy_, "Dryden", "step_wind_axes()");
  return advance();
}

Eigen::Vector3d Dryden::step() {
  BusyGuard guard(busy_, "Dryden", "step()");
  return to_ned(advance());
}

Eigen::Vector3d Dryden::gust_unchecked() const {
  const bool h = params_.horizontal_gusts;
  return Eigen::Vector3d(h ? out_u_ * u_.x(0) : 0.0, h ? out_v_.dot(v_.x) : 0.0,
                         params_.vertical_gusts ? out_w_.dot(w_.x) : 0.0);
}

Eigen::Vector3d Dryden::rates_unchecked() const {
  return Eigen::Vector3d(out_p_ * p_.x(0), out_q_.dot(w_.x), out_r_.dot(v_.x));
}

Eigen::Vector3d Dryden::gust_wind_axes() const {
  busy_.check("Dryden", "gust_wind_axes()");
  return gust_unchecked();
}

Eigen::Vector3d Dryden::gust_ned() const {
  busy_.check("Dryden", "gust_ned()");
  return to_ned(gust_unchecked());
}

Eigen::Vector3d Dryden::rates_wind_axes() const {
  busy_.check("Dryden", "rates_wind_axes()");
  return rates_unchecked();
}

Eigen::Vector3d Dryden::rates_ned() const {
  busy_.check("Dryden", "rates_ned()");
  return to_ned(rates_unchecked());
}

Eigen::Vector3d Dryden::to_ned(const Eigen::Vector3d& g) const {
  const double c = scales_.u_axis_ne.x(), s = scales_.u_axis_ne.y();
  return Eigen::Vector3d(c * g.x() - s * g.y(), s * g.x() + c * g.y(), g.z());
}

Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> Dryden::sample(Eigen::Index n, bool ned,
                                                                                      bool rates) {
  BusyGuard guard(busy_, "Dryden", "sample()");
  if (n < 0) fail("n must be non-negative, got ", n);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> out(n, rates ? 6 : 3);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d velocity = advance();
    out.row(i).head<3>() = (ned ? to_ned(velocity) : velocity).transpose();
    if (rates) out.row(i).tail<3>() = (ned ? to_ned(rates_unchecked()) : rates_unchecked()).transpose();
  }
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> dryden_psd(const DrydenScales& scales,
                                                                     const Eigen::VectorXd& frequency_hz) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(frequency_hz.size(), 3);
  for (Eigen::Index i = 0; i < frequency_hz.size(); ++i) out.row(i) = dryden_psd(scales, frequency_hz[i]).transpose();
  return out;
}

Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> dryden_rate_psd(const DrydenScales& scales,
                                                                          const Eigen::VectorXd& frequency_hz) {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> out(frequency_hz.size(), 3);
  for (Eigen::Index i = 0; i < frequency_hz.size(); ++i)
    out.row(i) = dryden_rate_psd(scales, frequency_hz[i]).transpose();
  return out;
}

}  // namespace snaphover

// Dryden turbulence, MIL-F-8785C low-altitude form (docs/model.md § Dryden turbulence).
//
// Intensities and scale lengths from the height h (in ft inside the formulas, raised to
// min_model_height, by default MIL-F-8785C's 10 ft floor) and the wind speed at 20 ft, W20:
//   L_w = h,  L_u = L_v = h / (0.177 + 0.000823 h)^1.2,
//   sigma_w = 0.1 W20,  sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
// Frozen turbulence convected past the vehicle at V = max(airspeed, |mean wind|) (in hover the
// mean wind carries the field past the vehicle), or, with convection = Airspeed, at a speed the
// caller sets as it goes (set_convection_speed: the vehicle's airspeed, at least
// airspeed_floor), as a Dryden block fed the airspeed every step does. One-sided spectra per rad/s of omega:
//   Phi_u = sigma_u^2 (2 L_u / (pi V)) / (1 + (L_u omega / V)^2)
//   Phi_v = sigma_v^2 (L_v / (pi V)) (1 + 3 (L_v omega / V)^2) / (1 + (L_v omega / V)^2)^2
// (Phi_w likewise), i.e. Phi = |H(j omega)|^2 for
//   H_u = sigma_u sqrt(2 L_u/(pi V)) / (1 + T_u s),
//   H_v = sigma_v sqrt(L_v/(pi V)) (1 + sqrt(3) T_v s) / (1 + T_v s)^2,   T = L / V,
// driven by white noise of unit one-sided PSD per rad/s, i.e. intensity q = pi
// (E[n(t) n(t')] = pi delta(t - t')).
//
// Realisation: H_u as one first-order lag; H_v and H_w as two equal lags in cascade,
// x1 = n/(1 + T s), x2 = x1/(1 + T s), y = K (sqrt(3) x1 + (1 - sqrt(3)) x2), which is exactly
// K (1 + sqrt(3) T s)/(1 + T s)^2 and keeps the states in the units of the output. Each axis is
// discretised exactly once at construction (matrix exponential and Van Loan's discrete noise
// covariance, or P - phi P phi^T for steps longer than the filter's time constants; env/lti.hpp),
// so the sampled series has the Dryden autocovariance at the sample instants for
// any dt; the initial state is drawn from the stationary distribution (no start-up transient).
//
// A convection speed that changes: the field is frozen in space (Taylor), so the filters are the
// V = 1 m/s ones in the distance travelled xi (T = L / (1 m/s) is L in metres, the noise white
// per metre) and each step advances xi by V dt: exactly the Dryden spectrum at any constant V,
// and a smooth change of V only changes how fast the vehicle moves through the same field.
// The filters are re-discretised when V changes (per frame in the closed loop).
//
// Where the gusts act: vertical_gusts / horizontal_gusts false give a zero w, resp. zero u and
// v, from step() and sample() (and so in the closed loop's wind); the stream of the others is
// unchanged, bit for bit.
//
// Axes: (u, v, w) are the longitudinal, lateral and vertical gusts of the wind axes: u along
// the horizontal mean wind, or along north when there is none; v 90 deg to the right of u
// (east for u north); w down. step() returns the gust in NED; the mean wind is not included
// (the closed loop adds params.mean_wind_ned).
//
// Rotational gusts (MIL-F-8785C, span b = params.span, default the rotor diameter 2R):
//   Phi_p = sigma_w^2/(V L_w) 0.8 (pi L_w/(4 b))^(1/3) / (1 + (4 b omega/(pi V))^2),
//   H_q = +(s/V)/(1 + (4 b/(pi V)) s) H_w,   H_r = -(s/V)/(1 + (3 b/(pi V)) s) H_v.
// They are the rotation rates of the air about the wind axes (aerodynamic rates = body rates
// minus these), with p_g = dw_g/dy, q_g = -dw_g/dx, r_g = dv_g/dx (Etkin) and the frozen field
// convected past the vehicle along +u, as by the mean wind (d/dx = -(1/V) d/dt): hence the
// signs. p_g is driven by its own noise, q_g and r_g are filtered w_g and v_g (same noise), so
// they are correlated with them as they must be. They are always generated (the velocity
// stream does not depend on whether a user reads them); the closed loop may ignore them.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "common/busy.hpp"
#include "common/random.hpp"

namespace snaphover {

// How the gust field is convected past the vehicle.
enum class GustConvection {
  Fixed,     // at V = max(airspeed, |mean wind|), fixed for the run (MIL-F-8785C's frozen field)
  Airspeed,  // at the vehicle's airspeed as it flies, at least airspeed_floor (set_convection_speed)
};
const char* gust_convection_name(GustConvection c);  // "fixed", "airspeed"
GustConvection gust_convection_from_name(const char* name);

struct DrydenParams {
  double w20 = 5.0;       // wind speed at 20 ft (6.1 m) above ground, m/s; sets sigma_w = 0.1 W20
  double height = 1.0;    // height above ground, m (0 .. 304.8 m; below min_model_height the model uses that)
  double airspeed = 5.0;  // vehicle air speed used as convection speed, m/s (Airspeed: the initial one)
  GustConvection convection = GustConvection::Fixed;
  double airspeed_floor = 0.5;  // m/s, the least convection speed with convection = Airspeed
  // The height below which the formulas use this one, m: MIL-F-8785C's 10 ft (3.048 m). 0: the
  // true height (which must then be positive).
  double min_model_height = 3.048;
  bool vertical_gusts = true;    // false: w = 0 (no vertical gust through the rotor disc)
  bool horizontal_gusts = true;  // false: u = v = 0
  std::uint64_t seed = 0;
  Eigen::Vector3d mean_wind_ned = Eigen::Vector3d::Zero();  // steady wind, m/s (added by the loop)
  // b of the rotational gusts, m: the rotor diameter 2R of the vehicle the gusts act on. 0: not
  // given; the closed loop sets its vehicle's 2R (a Dryden of its own needs a positive span).
  double span = 0.0;

  void validate() const;  // throws std::invalid_argument naming the field

  /// f(name, member) for every field, in order: the one list of them (bindings, Python).
  template <typename F>
  static void for_each_field(F&& f) {
    f("w20", &DrydenParams::w20);
    f("height", &DrydenParams::height);
    f("airspeed", &DrydenParams::airspeed);
    f("seed", &DrydenParams::seed);
    f("mean_wind_ned", &DrydenParams::mean_wind_ned);
    f("span", &DrydenParams::span);
    f("convection", &DrydenParams::convection);
    f("airspeed_floor", &DrydenParams::airspeed_floor);
    f("min_model_height", &DrydenParams::min_model_height);
    f("vertical_gusts", &DrydenParams::vertical_gusts);
    f("horizontal_gusts", &DrydenParams::horizontal_gusts);
  }
};

// The model's derived numbers for one DrydenParams.
struct DrydenScales {
  double model_height = 0.0;      // height used by the formulas, m (>= 10 ft)
  double convection_speed = 0.0;  // V = max(airspeed, |mean wind|), m/s
  Eigen::Vector3d sigma = Eigen::Vector3d::Zero();          // (sigma_u, sigma_v, sigma_w), m/s
  Eigen::Vector3d scale_length = Eigen::Vector3d::Zero();   // (L_u, L_v, L_w), m
  Eigen::Vector3d time_constant = Eigen::Vector3d::Zero();  // L / V, s
  Eigen::Vector2d u_axis_ne = Eigen::Vector2d(1.0, 0.0);    // unit (north, east) direction of u
  Eigen::Vector3d rate_time_constant = Eigen::Vector3d::Zero();  // 4b/(pi V), 4b/(pi V), 3b/(pi V), s
  Eigen::Vector3d sigma_rates = Eigen::Vector3d::Zero();  // stationary std of (p_g, q_g, r_g), rad/s
};

DrydenScales dryden_scales(const DrydenParams& params);

// Analytic one-sided PSD of (u, v, w) per Hz at frequency f >= 0 (Hz): 2 pi Phi(2 pi f), so
// that its integral over f in [0, inf) is sigma^2.
Eigen::Vector3d dryden_psd(const DrydenScales& scales, double frequency_hz);
// The same at every frequency of `frequency_hz`: one row each.
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> dryden_psd(const DrydenScales& scales,
                                                                     const Eigen::VectorXd& frequency_hz);
// The same for the rotational gusts (p_g, q_g, r_g), (rad/s)^2/Hz.
Eigen::Vector3d dryden_rate_psd(const DrydenScales& scales, double frequency_hz);
Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> dryden_rate_psd(const DrydenScales& scales,
                                                                          const Eigen::VectorXd& frequency_hz);

class Dryden {
 public:
  Dryden(const DrydenParams& params, double dt);

  // Thread rule (common/busy.hpp): one call at a time. sample() (called without the GIL),
  // step(), step_wind_axes() and reset() mark the generator busy; any of them, or a read of the
  // gust, rates or time, from another thread meanwhile throws std::runtime_error ("Dryden is
  // busy: ...").
  bool running() const { return busy_.busy(); }

  // Restart from the seed: the same series again.
  void reset();
  // Advance one dt; the new gust in NED (m/s).
  Eigen::Vector3d step();
  // convection = Airspeed only: the convection speed from the next step on, m/s (raised to
  // airspeed_floor; finite, at most 1000 m/s). Re-discretises the filters when it changes.
  void set_convection_speed(double speed);
  double convection_speed() const { return convection_speed_; }
  // Advance one dt; the new gust as (u, v, w) in wind axes (m/s).
  Eigen::Vector3d step_wind_axes();
  // The current gust without advancing (wind axes / NED).
  Eigen::Vector3d gust_wind_axes() const;
  Eigen::Vector3d gust_ned() const;
  // The current rotational gust (p_g, q_g, r_g), rad/s, about the wind axes / about NED axes.
  Eigen::Vector3d rates_wind_axes() const;
  Eigen::Vector3d rates_ned() const;
  // n consecutive steps, one row each (wind axes, or NED if ned is true): (u, v, w), m/s, or
  // with rates (u, v, w, p, q, r), m/s and rad/s.
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> sample(Eigen::Index n, bool ned = false,
                                                                                bool rates = false);

  const DrydenParams& params() const { return params_; }
  const DrydenScales& scales() const { return scales_; }
  double dt() const { return dt_; }
  double time() const {
    busy_.check("Dryden", "time");
    return static_cast<double>(steps_) * dt_;
  }

 private:
  // x[k+1] = phi x[k] + noise n[k], n[k] ~ N(0, I); the initial x ~ stationary * N(0, I).
  template <int N>
  struct Filter {
    Eigen::Matrix<double, N, N> phi, noise, stationary;
    Eigen::Matrix<double, N, 1> x;
    void start(Rng& rng);
    void advance(Rng& rng);
  };

  Eigen::Vector3d to_ned(const Eigen::Vector3d& wind_axes) const;
  // The unguarded parts (a guarded call uses them): one step, the gust and rates in wind axes.
  Eigen::Vector3d advance();
  Eigen::Vector3d gust_unchecked() const;
  void discretize(double step);  // the filters for one step of `step` (s, or m of xi)
  Eigen::Vector3d rates_unchecked() const;
  void draw_initial_state();

  DrydenParams params_;
  DrydenScales scales_;
  double dt_;
  double convection_speed_ = 0.0;  // V now, m/s
  std::int64_t steps_ = 0;
  Rng rng_;
  // u and p: one lag each; v and w: two lags (the Dryden filter) plus the lag that turns them
  // into r_g and q_g. Outputs are linear in the states.
  Filter<1> u_, p_;
  Filter<3> v_, w_;
  // The continuous filters (re-discretised when the convection speed changes).
  Eigen::Matrix<double, 1, 1> a_u_, b_u_, a_p_, b_p_;
  Eigen::Matrix3d a_v_, a_w_;
  Eigen::Vector3d b_v_, b_w_;
  Eigen::RowVector3d out_v_, out_w_, out_r_, out_q_;
  double out_u_ = 0.0, out_p_ = 0.0;
  BusyFlag busy_;
};

}  // namespace snaphover

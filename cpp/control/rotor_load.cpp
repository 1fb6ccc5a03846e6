#include "control/rotor_load.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {

RotorLoadModel::RotorLoadModel(const HelicopterParams& params) {
  params.validate();
  const RotorConstants k(params);
  mass_ = params.mass;
  gravity_ = params.gravity;
  radius_ = params.rotor_radius;
  tail_arm_ = params.tail_arm;
  thrust_scale_ = k.thrust_scale;
  c0_ = k.a_sigma * params.blade_pitch / 6.0;
  c1_ = 0.25 * k.a_sigma;
  profile_torque_ = k.solidity * params.profile_drag / 8.0;
}

double RotorLoadModel::thrust_coefficient(double specific_force_z, double rotor_speed) const {
  require_finite(specific_force_z, "RotorLoadModel: specific_force_z");
  require_positive(rotor_speed, "RotorLoadModel: rotor_speed");
  return -mass_ * specific_force_z / (thrust_scale_ * rotor_speed * rotor_speed);
}

double RotorLoadModel::torque_coefficient(double ct) const {
  return ct * (c0_ - ct) / c1_ + profile_torque_;
}

double RotorLoadModel::axial_thrust_coefficient(double mu_z) const {
  require_finite(mu_z, "RotorLoadModel: mu_z");
  // 2 v^2 + (2 mu_z + c1) v - c0 = 0, the positive root (normal working state).
  const double b = 2.0 * mu_z + c1_;
  const double v = (-b + std::sqrt(b * b + 8.0 * c0_)) / 4.0;
  return c0_ - c1_ * v;
}

double RotorLoadModel::torque(double cq, double rotor_speed) const {
  return cq * thrust_scale_ * rotor_speed * rotor_speed * radius_;
}

double RotorLoadModel::thrust(double ct, double rotor_speed) const {
  return ct * thrust_scale_ * rotor_speed * rotor_speed;
}

void GustFeedforward::validate() const {
  require_non_negative(yaw_lead, "ControllerConfig.gust.yaw_lead");
  require_positive(yaw_lag, "ControllerConfig.gust.yaw_lag");
  require_non_negative(height_lead, "ControllerConfig.gust.height_lead");
  require_positive(height_lag, "ControllerConfig.gust.height_lag");
}

void GustObserver::reset() {
  filtered_torque_ = filtered_thrust_ = 0.0;
  tail_thrust_ = rotor_speed_ = 0.0;
  gust_torque_ = gust_thrust_ = 0.0;
  started_ = false;
}

void GustObserver::set_reference(double specific_force_z, double rotor_speed) {
  require_finite(specific_force_z, "GustObserver.set_reference: specific_force_z");
  require_positive(rotor_speed, "GustObserver.set_reference: rotor_speed");
  const double ct = model_.thrust_coefficient(specific_force_z, rotor_speed);
  reference_torque_coefficient_ = model_.torque_coefficient(ct);
  reference_thrust_offset_ = ct - model_.axial_thrust_coefficient(0.0);
}

void GustObserver::update(double specific_force_z, double rotor_speed, double climb_rate, double dt) {
  if (!config_.yaw && !config_.height) return;
  require_finite(specific_force_z, "GustObserver: specific_force_z");
  require_positive(rotor_speed, "GustObserver: rotor_speed");
  require_finite(climb_rate, "GustObserver: climb_rate");
  const RotorLoadModel& m = model_;
  const double ct = m.thrust_coefficient(specific_force_z, rotor_speed);
  // Torque: everything the calm-hover Omega^2 law (the rotor-speed feedforward) does not
  // explain. Thrust: what the vehicle's own climb does not explain (that part is the rotor's
  // natural heave damping, which the height loop was tuned with; cancelling it would not help).
  gust_torque_ = m.torque(m.torque_coefficient(ct) - reference_torque_coefficient_, rotor_speed);
  const double ct_own = m.axial_thrust_coefficient(-climb_rate / (rotor_speed * m.rotor_radius()));
  gust_thrust_ = m.thrust(ct - ct_own - reference_thrust_offset_, rotor_speed);

  // Lag (backward Euler), then lead: filtered + lead * its rate.
  if (!started_) {  // start on the first sample, so a run begins without a transient
    filtered_torque_ = gust_torque_;
    filtered_thrust_ = gust_thrust_;
    started_ = true;
  }
  const double previous_torque = filtered_torque_, previous_thrust = filtered_thrust_;
  filtered_torque_ += dt / (config_.yaw_lag + dt) * (gust_torque_ - filtered_torque_);
  filtered_thrust_ += dt / (config_.height_lag + dt) * (gust_thrust_ - filtered_thrust_);
  const double torque_led = filtered_torque_ + config_.yaw_lead * (filtered_torque_ - previous_torque) / dt;
  const double thrust_led = filtered_thrust_ + config_.height_lead * (filtered_thrust_ - previous_thrust) / dt;
  // Tail thrust balancing the torque (N = Q - l_tr Y); rotor speed cancelling the thrust at
  // fixed C_T (dT/dOmega = 2 T / Omega).
  tail_thrust_ = torque_led / m.tail_arm();
  const double thrust_now = m.thrust(ct, rotor_speed);
  rotor_speed_ = thrust_now > 0.0 ? -thrust_led * rotor_speed / (2.0 * thrust_now) : 0.0;
}

}  // namespace snaphover

#include "control/estimators.hpp"

#include <cmath>

#include "common/check.hpp"

namespace snaphover {

void HeightFilterParams::validate() const {
  if (!(alpha >= 0.0 && alpha <= 1.0)) fail("HeightFilterParams.alpha must be in [0, 1], got ", alpha);
  if (!(beta >= 0.0 && beta <= 1.0)) fail("HeightFilterParams.beta must be in [0, 1], got ", beta);
}

SnapshotHeightFilter::SnapshotHeightFilter(const HeightFilterParams& params, double gravity)
    : params_(params), gravity_(gravity) {
  params_.validate();
  require_positive(gravity, "SnapshotHeightFilter gravity");
}

void SnapshotHeightFilter::reset(double z0, double climb_rate) {
  require_positive(z0, "SnapshotHeightFilter z0");
  require_finite(climb_rate, "SnapshotHeightFilter climb_rate");
  z0_ = z0;
  height_ = z0;
  climb_rate_ = climb_rate;
  initialised_ = true;
}

void SnapshotHeightFilter::predict(double specific_force_down, double dt) {
  if (!initialised_) return;
  // Eq 12 uses the previous climb rate, eq 11 then advances it.
  const double previous_rate = climb_rate_;
  climb_rate_ -= (specific_force_down + gravity_) * dt;
  height_ += previous_rate * dt;
}

void SnapshotHeightFilter::correct_climb_rate(double loom_per_second) {
  if (!initialised_ || !std::isfinite(loom_per_second)) return;
  const double scale = params_.loom_scale_by_estimate ? height_ : z0_;
  climb_rate_ = (1.0 - params_.alpha) * climb_rate_ + params_.alpha * loom_per_second * scale;
}

void SnapshotHeightFilter::correct_height(double range) {
  if (!initialised_ || !std::isfinite(range)) return;
  height_ = (1.0 - params_.beta) * height_ + params_.beta * range;
}

double SnapshotHeightFilter::range_from_scale_change(double z0, double s) {
  if (!(s > -1.0)) fail("snapshot scale change must be > -1, got ", s);
  return z0 / (1.0 + s);
}

LoomHeightIntegrator::LoomHeightIntegrator(double initial_height) { reset(initial_height); }

void LoomHeightIntegrator::reset(double initial_height) {
  require_positive(initial_height, "LoomHeightIntegrator initial_height");
  height_ = initial_height;
  frames_ = 0;
}

double LoomHeightIntegrator::update(double loom_per_frame) {
  require_finite(loom_per_frame, "loom_per_frame");
  if (loom_per_frame >= 1.0) fail("loom_per_frame must be < 1, got ", loom_per_frame);
  height_ /= (1.0 - loom_per_frame);
  ++frames_;
  return height_;
}

void VelocityFilterParams::validate() const {
  if (!(gain >= 0.0 && gain <= 1.0)) fail("velocity_filter.gain must be in [0, 1], got ", gain);
}

FlowVelocityFilter::FlowVelocityFilter(const VelocityFilterParams& params) : params_(params) {
  params_.validate();
}

void FlowVelocityFilter::reset() {
  velocity_.setZero();
  sum_.setZero();
  time_ = 0.0;
  initialised_ = false;
}

void FlowVelocityFilter::predict(const Eigen::Vector2d& acceleration_ne, double dt) {
  require_positive(dt, "FlowVelocityFilter dt");
  if (!acceleration_ne.allFinite()) fail("FlowVelocityFilter: acceleration_ne must be finite, got (", acceleration_ne[0], ", ", acceleration_ne[1], ")");
  // Trapezoidal mean over the step: the estimate at its start and its end.
  const Eigen::Vector2d start = velocity_;
  velocity_ += acceleration_ne * dt;
  sum_ += 0.5 * (start + velocity_) * dt;
  time_ += dt;
}

void FlowVelocityFilter::correct(const Eigen::Vector2d& flow_velocity_ne) {
  if (!flow_velocity_ne.allFinite()) return;
  if (!initialised_ || time_ <= 0.0) {
    velocity_ = flow_velocity_ne;
    initialised_ = true;
  } else {
    velocity_ += params_.gain * (flow_velocity_ne - sum_ / time_);
  }
  sum_.setZero();
  time_ = 0.0;
}

}  // namespace snaphover

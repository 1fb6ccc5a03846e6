// The memory a run's recorded telemetry takes, known from its configuration before the first
// frame: the rows of each table (sim/records.hpp) times the bytes of a row. ClosedLoop checks it
// against ClosedLoopConfig::max_telemetry_bytes when it is built, and reserves the rows (so that
// they never move, and a reader can keep them without a copy: sim/telemetry.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "sim/config.hpp"

namespace snaphover {

// The rows and bytes of each table of a whole run (a run that stops early records fewer).
struct TelemetryEstimate {
  std::size_t camera_rows = 0, dynamics_rows = 0, image_rows = 0, state_rows = 0;
  std::size_t camera = 0;    // bytes: CameraRecord, one row per frame
  std::size_t dynamics = 0;  // DynamicsRecord, every record_dynamics_every-th step (record_dynamics)
  std::size_t images = 0;    // ImageRecord, every record_frames-th frame (with a camera)
  std::size_t states = 0;    // state_history (record_states): kNumRecorded doubles a row
  std::size_t total() const { return camera + dynamics + images + states; }
};
// Throws std::invalid_argument as ClosedLoopConfig::validate_timing() for a duration, dt or
// frame rate that is no run.
TelemetryEstimate estimate_telemetry(const ClosedLoopConfig& config);

// The bytes of memory this process may still take now: MemAvailable of /proc/meminfo, or less
// where the process's cgroup (a container) sets a lower limit; 0 where neither can be read.
std::int64_t available_memory();
// Where the available memory cannot be read (not Linux), the default limit is this.
constexpr std::int64_t kFallbackTelemetryLimit = std::int64_t{2} << 30;  // 2 GiB
// The limit config.max_telemetry_bytes sets, in bytes (0: none): itself when positive; for
// kAutoTelemetryLimit half of available_memory() (kFallbackTelemetryLimit where unknown).
std::int64_t telemetry_limit(const ClosedLoopConfig& config);

// A run refused because its telemetry would not fit (std::invalid_argument, Python ValueError:
// snaphover.TelemetryTooLarge). what() gives the estimate, the limit and the settings that
// shrink it.
class TelemetryTooLarge : public std::invalid_argument {
 public:
  TelemetryTooLarge(const std::string& what, std::size_t estimate, std::int64_t limit)
      : std::invalid_argument(what), estimate_(estimate), limit_(limit) {}
  std::size_t estimate() const { return estimate_; }
  std::int64_t limit() const { return limit_; }

 private:
  std::size_t estimate_;
  std::int64_t limit_;
};

// Throws TelemetryTooLarge if the run's estimated telemetry exceeds its limit; returns the
// estimate otherwise.
TelemetryEstimate check_telemetry_budget(const ClosedLoopConfig& config);

// "171 MB" (decimal units, 3 significant digits).
std::string format_bytes(double bytes);

}  // namespace snaphover

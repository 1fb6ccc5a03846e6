#include "sim/telemetry_budget.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "model/state.hpp"
#include "sim/records.hpp"
#include "sim/telemetry.hpp"

namespace snaphover {

TelemetryEstimate estimate_telemetry(const ClosedLoopConfig& c) {
  c.validate_timing();  // (the frame and step counts of a run that cannot be would be nonsense)
  TelemetryEstimate e;
  const std::size_t frames = static_cast<std::size_t>(std::max(c.total_frames(), 0));
  const std::size_t steps = frames * static_cast<std::size_t>(std::max(c.steps_per_frame(), 0));
  e.camera_rows = frames;
  e.camera = frames * TelemetryTable::row_bytes(CameraRecord{});
  if (c.record_dynamics) {
    const std::size_t every = static_cast<std::size_t>(std::max(c.record_dynamics_every, 1));
    e.dynamics_rows = (steps + every - 1) / every;  // steps 0, k, 2k, ... of the run
    e.dynamics = e.dynamics_rows * TelemetryTable::row_bytes(DynamicsRecord{});
  }
  if (c.record_frames > 0 && c.camera_enabled) {
    const std::size_t every = static_cast<std::size_t>(c.record_frames);
    e.image_rows = (frames + every - 1) / every;  // frames 0, n, 2n, ...
    e.images = e.image_rows * TelemetryTable::row_bytes(ImageRecord::of_size(c.camera_height, c.camera_width));
  }
  if (c.record_states) {
    e.state_rows = steps + 1;  // the initial state, then one a step
    e.states = e.state_rows * static_cast<std::size_t>(kNumRecorded) * sizeof(double);
  }
  return e;
}

namespace {

// The first number of the first line of `path` that starts with `key` (the whole file's first
// number for an empty key); -1 if there is none ("max" of a cgroup v2 limit: none either).
std::int64_t read_number(const char* path, const std::string& key = "") {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size(), key) != 0) continue;
    std::istringstream fields(line.substr(key.size()));
    long long value = -1;
    if (fields >> value && value >= 0) return value;
    return -1;
  }
  return -1;
}

}  // namespace

std::int64_t available_memory() {
  std::int64_t available = -1;
  const std::int64_t kib = read_number("/proc/meminfo", "MemAvailable:");
  if (kib >= 0) available = kib * 1024;
  // A container's limit (cgroup v2, else v1) as seen from inside it: what is left of it.
  std::int64_t limit = read_number("/sys/fs/cgroup/memory.max");
  std::int64_t used = read_number("/sys/fs/cgroup/memory.current");
  if (limit < 0 || used < 0) {
    limit = read_number("/sys/fs/cgroup/memory/memory.limit_in_bytes");
    used = read_number("/sys/fs/cgroup/memory/memory.usage_in_bytes");
  }
  // (v1 writes "no limit" as a huge number: only a limit below the machine's memory counts.)
  if (limit >= 0 && used >= 0 && (available < 0 || limit - used < available))
    available = std::max<std::int64_t>(limit - used, 0);
  return std::max<std::int64_t>(available, 0);
}

std::int64_t telemetry_limit(const ClosedLoopConfig& config) {
  if (config.max_telemetry_bytes != ClosedLoopConfig::kAutoTelemetryLimit) return config.max_telemetry_bytes;
  const std::int64_t available = available_memory();
  return available > 0 ? available / 2 : kFallbackTelemetryLimit;
}

std::string format_bytes(double bytes) {
  static const char* const kUnits[] = {"B", "kB", "MB", "GB", "TB"};
  int unit = 0;
  while (bytes >= 999.5 && unit < 4) {
    bytes /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 ? "%.0f %s" : "%.3g %s", bytes, kUnits[unit]);
  return text;
}

TelemetryEstimate check_telemetry_budget(const ClosedLoopConfig& c) {
  const TelemetryEstimate e = estimate_telemetry(c);
  const std::int64_t limit = telemetry_limit(c);
  if (limit <= 0 || e.total() <= static_cast<std::size_t>(limit)) return e;
  std::ostringstream m;
  m << "the run's telemetry would take " << format_bytes(static_cast<double>(e.total())) << " (" << e.total()
    << " bytes: camera rate " << format_bytes(static_cast<double>(e.camera));
  if (c.record_dynamics) m << ", dynamics rate " << format_bytes(static_cast<double>(e.dynamics));
  if (e.images > 0) m << ", kept images " << format_bytes(static_cast<double>(e.images));
  if (c.record_states) m << ", states " << format_bytes(static_cast<double>(e.states));
  m << "), more than the limit of " << format_bytes(static_cast<double>(limit));
  if (c.max_telemetry_bytes == ClosedLoopConfig::kAutoTelemetryLimit) {
    const std::int64_t available = available_memory();
    m << (available > 0 ? " (half the " + format_bytes(static_cast<double>(available)) + " of memory available)"
                        : std::string(" (the default where the available memory is unknown)"));
  } else {
    m << " (max_telemetry_bytes = " << c.max_telemetry_bytes << ")";
  }
  m << ". Shrink it with";
  const char* sep = " ";
  if (c.record_dynamics && e.dynamics > 0) {
    m << sep << "record_dynamics = False (saves " << format_bytes(static_cast<double>(e.dynamics))
      << ") or record_dynamics_every = k (a dynamics row every k-th step";
    if (c.record_dynamics_every > 1) m << "; now " << c.record_dynamics_every;
    // The smallest stride that fits, if the other tables leave room for a row.
    const std::size_t others = e.total() - e.dynamics, row = TelemetryTable::row_bytes(DynamicsRecord{});
    const std::size_t steps = static_cast<std::size_t>(c.total_frames()) * static_cast<std::size_t>(c.steps_per_frame());
    if (static_cast<std::size_t>(limit) > others && (static_cast<std::size_t>(limit) - others) / row >= 1) {
      const std::size_t rows = (static_cast<std::size_t>(limit) - others) / row;
      m << "; k = " << (steps + rows - 1) / rows << " fits";
    }
    m << ")";
    sep = ", ";
  }
  if (e.images > 0) {
    m << sep << "record_frames = a larger n or 0 (now " << c.record_frames << ": saves up to "
      << format_bytes(static_cast<double>(e.images)) << ")";
    sep = ", ";
  }
  if (c.record_states) {
    m << sep << "record_states = False (saves " << format_bytes(static_cast<double>(e.states)) << ")";
    sep = ", ";
  }
  const double per_second = static_cast<double>(e.total()) / c.duration;
  // The duration that fits, rounded down to 3 significant digits (so that the one said fits).
  const double fits = static_cast<double>(limit) / per_second;
  const double unit = std::pow(10.0, std::floor(std::log10(fits)) - 2.0);
  m << sep << "a shorter duration (now " << c.duration << " s, " << format_bytes(per_second * 60.0)
    << " a simulated minute: about " << std::floor(fits / unit) * unit << " s fits); or raise "
    << "max_telemetry_bytes (0: no limit)";
  throw TelemetryTooLarge(m.str(), e.total(), limit);
}

}  // namespace snaphover

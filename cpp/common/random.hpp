// The one random generator of the core: a seeded stream that is bit-identical on every
// platform and compiler, so the same seed gives the same simulation everywhere.
//
// - Seeding: splitmix64 expands the 64-bit seed into the 256-bit xoshiro state (the seeding
//   its authors recommend; it never produces the all-zero state).
// - Generator: xoshiro256** 1.0 (Blackman and Vigna 2018), period 2^256 - 1.
// - Substreams: Rng(seed, stream) applies the xoshiro256 jump (2^128 steps) `stream` times, so
//   one seed feeds several consumers (turbulence, IMU noise, ...) with non-overlapping streams.
// - uniform(): the top 53 bits scaled by 2^-53, exactly uniform on the doubles k 2^-53 in [0, 1).
// - normal(): Marsaglia's polar method with the second variate cached. Its logarithm is
//   computed here (deterministic_log) from IEEE +, -, *, / only, because std::log is not
//   required to round identically across C libraries; sqrt is correctly rounded by IEEE 754.
//   No standard-library distribution is used: their streams differ between implementations.
// The arithmetic must not be contracted into FMAs (the build uses ISO C++ without
// -ffast-math; the pragma below covers compilers that contract by default).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace snaphover {

// splitmix64 (Steele, Lea and Flood 2014): the seeding generator.
inline std::uint64_t splitmix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// A component's seed from a run's: one splitmix64 step of seed + stream * golden gamma, so
// that every (seed, stream) gives its own stream (seed + k would wrap into another run's).
inline std::uint64_t derived_seed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t state = seed + stream * 0x9E3779B97F4A7C15ull;
  return splitmix64(state);
}

// Natural logarithm of a positive finite double from exact IEEE operations only:
// x = m 2^e with m in [sqrt(1/2), sqrt(2)), log m = 2 atanh(s) with s = (m - 1)/(m + 1),
// |s| <= 0.1716, summed to s^25 (truncation < 1e-18), ln 2 split in fdlibm's hi/lo parts.
// Accurate to about 1 ulp; returns -inf for 0 and NaN for negative or NaN input.
inline double deterministic_log(double x) {
  if (!(x > 0.0)) return x == 0.0 ? -HUGE_VAL : std::nan("");
  if (std::isinf(x)) return x;
  int exponent = 0;
  double m = std::frexp(x, &exponent);  // exact: m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;  // exact
    exponent -= 1;
  }
  const double s = (m - 1.0) / (m + 1.0);  // m - 1 is exact (Sterbenz)
  const double z = s * s;
  // 1 + z/3 + z^2/5 + ... + z^12/25, Horner from the smallest term.
  double series = 1.0 / 25.0;
  for (int k = 11; k >= 0; --k) series = 1.0 / (2 * k + 1) + z * series;
  constexpr double ln2_hi = 6.93147180369123816490e-01;  // 32 significant bits: e * ln2_hi exact
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double e = static_cast<double>(exponent);
  return e * ln2_hi + (2.0 * s * series + e * ln2_lo);
}

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0, std::uint64_t stream = 0) { reseed(seed, stream); }

  // Restart the stream of (seed, stream) from its beginning; clears the cached normal.
  void reseed(std::uint64_t seed, std::uint64_t stream = 0) {
    std::uint64_t sm = seed;
    for (auto& word : state_) word = splitmix64(sm);
    for (std::uint64_t k = 0; k < stream; ++k) jump();
    has_cached_normal_ = false;
    cached_normal_ = 0.0;
  }

  // The next 64 raw bits (xoshiro256**).
  std::uint64_t next_u64() {
    const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const std::uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }

  // Uniform on [0, 1): top 53 bits times 2^-53.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

  // Uniform on [low, high).
  double uniform(double low, double high) { return low + (high - low) * uniform(); }

  // Standard normal, Marsaglia polar method: draw (x, y) uniform in the square (-1, 1)^2 until
  // 0 < s = x^2 + y^2 < 1, then x f and y f with f = sqrt(-2 ln(s)/s) are two independent
  // standard normals; the second is returned by the next call.
  double normal() {
    if (has_cached_normal_) {
      has_cached_normal_ = false;
      return cached_normal_;
    }
    double x = 0.0, y = 0.0, s = 0.0;
    do {
      x = 2.0 * uniform() - 1.0;
      y = 2.0 * uniform() - 1.0;
      s = x * x + y * y;
    } while (s >= 1.0 || s == 0.0);
    const double factor = std::sqrt(-2.0 * deterministic_log(s) / s);
    cached_normal_ = y * factor;
    has_cached_normal_ = true;
    return x * factor;
  }

  // n draws into out, the same stream as n calls.
  void fill_uniform(double* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[i] = uniform();
  }
  void fill_normal(double* out, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) out[i] = normal();
  }

  // Normal with the given mean and standard deviation.
  double normal(double mean, double stddev) { return mean + stddev * normal(); }

  // Advance the state by 2^128 steps (the xoshiro256 jump polynomial).
  void jump() {
    static constexpr std::uint64_t kJump[4] = {0x180EC6D33CFD0ABAull, 0xD5A61266F0C9392Cull,
                                               0xA9582618E03FC9AAull, 0x39ABDC4529B1661Cull};
    std::uint64_t s[4] = {0, 0, 0, 0};
    for (std::uint64_t word : kJump) {
      for (int bit = 0; bit < 64; ++bit) {
        if (word & (std::uint64_t{1} << bit)) {
          for (int i = 0; i < 4; ++i) s[i] ^= state_[i];
        }
        next_u64();
      }
    }
    for (int i = 0; i < 4; ++i) state_[i] = s[i];
    has_cached_normal_ = false;
  }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t state_[4] = {0, 0, 0, 0};
  bool has_cached_normal_ = false;
  double cached_normal_ = 0.0;
};

}  // namespace snaphover

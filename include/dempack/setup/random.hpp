#pragma once
// Seeded random numbers that give the same bits on every platform and standard library.
//
// std::uniform_real_distribution and std::normal_distribution are implementation-defined (libstdc++,
// libc++ and MSVC return different numbers for the same engine state), so dempack draws its own:
//   - engine: xoshiro256** (Blackman & Vigna 2018), state seeded by SplitMix64 as its authors advise;
//   - uniform doubles: the top 53 bits of one output times 2^-53, exact in [0, 1);
//   - normal deviates: Marsaglia's polar method with a logarithm built from +, -, *, / and frexp
//     only (portable_log), because std::log is not required to be correctly rounded and differs
//     between C libraries in the last bit.
// IEEE-754 +, -, *, / and sqrt are correctly rounded, so the bits are the same everywhere as long
// as the compiler does not fuse a*b+c into one FMA. x86-64 builds at the default -march never do;
// on targets with FMA (aarch64, -march=native) -ffp-contract=off keeps the bits, and the dempack
// CMake target sets it (CMakeLists.txt); a build that does not use the target must pass it itself.
#include <array>
#include <cmath>
#include <cstdint>

namespace dempack {

/// SplitMix64: a 64-bit counter passed through a bijective mixer. Used only to expand seeds.
class SplitMix64 {
 public:
  explicit constexpr SplitMix64(std::uint64_t seed) noexcept : state_(seed) {}

  constexpr std::uint64_t next() noexcept {
    state_ += 0x9e3779b97f4a7c15ull;
    return mix(state_);
  }

  /// The output mixer alone (a bijection of the 64-bit integers).
  static constexpr std::uint64_t mix(std::uint64_t z) noexcept {
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }

 private:
  std::uint64_t state_;
};

/// ln(x) for finite x > 0 from exactly rounded operations only: x = m 2^e with m in
/// [sqrt(1/2), sqrt(2)), ln m = 2 atanh(z), z = (m-1)/(m+1), |z| < 0.172, summed as a 13-term
/// odd series (the first omitted term is below 1e-20 of the result). Within a few ulp of the true
/// value; what matters here is that it is the same function on every platform.
inline double portable_log(double x) noexcept {
  int e = 0;
  double m = std::frexp(x, &e);   // exact: m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  const double z = (m - 1.0) / (m + 1.0);
  const double z2 = z * z;
  double series = 1.0 / 25.0;
  for (int k = 11; k >= 0; --k) series = series * z2 + 1.0 / (2.0 * k + 1.0);
  // ln 2 split so that e * ln2_hi is exact for |e| < 2^11.
  constexpr double ln2_hi = 6.93147180369123816490e-01;
  constexpr double ln2_lo = 1.90821492927058770002e-10;
  const double ed = static_cast<double>(e);
  return ed * ln2_hi + (ed * ln2_lo + 2.0 * z * series);
}

/// xoshiro256**: 256 bits of state, period 2^256 - 1. `stream` selects an independent sequence for
/// the same user seed (dempack uses one stream per purpose, so that drawing radii and placing
/// particles never share numbers).
class Rng {
 public:
  using result_type = std::uint64_t;
  using State = std::array<std::uint64_t, 4>;

  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0) noexcept {
    SplitMix64 sm(stream == 0 ? seed : seed ^ SplitMix64::mix(stream + 0x6a09e667f3bcc909ull));
    for (auto& w : s_) w = sm.next();
  }

  /// Restores a saved state (checkpoints); the all-zero state is the one xoshiro cannot leave.
  static Rng from_state(const State& s) noexcept {
    Rng r(0);
    r.s_ = s;
    return r;
  }
  const State& state() const noexcept { return s_; }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return ~std::uint64_t{0}; }
  result_type operator()() noexcept { return next(); }

  std::uint64_t next() noexcept {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform on [0, 1) with 53 random bits (every value a multiple of 2^-53).
  double uniform01() noexcept { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Uniform on [a, b).
  double uniform(double a, double b) noexcept { return a + (b - a) * uniform01(); }

  /// Standard normal deviate (Marsaglia polar method). Each call consumes a whole accepted pair and
  /// returns one of the two, so that the state alone (no cached deviate) describes the generator.
  double normal() noexcept {
    for (;;) {
      const double u = 2.0 * uniform01() - 1.0;
      const double v = 2.0 * uniform01() - 1.0;
      const double s = u * u + v * v;
      if (s >= 1.0 || s == 0.0) continue;
      return u * std::sqrt(-2.0 * portable_log(s) / s);
    }
  }

 private:
  static constexpr std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }
  State s_{};
};

}  // namespace dempack

#pragma once
// Deterministic random numbers. All randomness of a run derives from one root
// seed through DeriveSeed(), so a stored seed reproduces a result exactly, on
// any thread or MPI rank. The generators are specified here (xoshiro256**,
// SplitMix64, Box-Muller), not taken from <random>, whose distributions differ
// between standard libraries.
#include <cmath>
#include <cstdint>
#include <initializer_list>

namespace hrlq {

inline uint64_t SplitMix64(uint64_t& state) {
  uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// A seed for a named sub-stream: DeriveSeed(root, {tag, iteration, k}), the
// tags in one table (core/seed_tags.h).
inline uint64_t DeriveSeed(uint64_t root, std::initializer_list<uint64_t> path) {
  uint64_t s = root;
  uint64_t out = SplitMix64(s);
  for (uint64_t p : path) {
    s = out ^ (p * 0xd1b54a32d192ed03ULL + 0x8bb84b93962eacc9ULL);
    out = SplitMix64(s);
  }
  return out;
}

class Rng {
 public:
  explicit Rng(uint64_t seed) { Seed(seed); }
  void Seed(uint64_t seed) {
    uint64_t s = seed;
    for (auto& w : s_) w = SplitMix64(s);
    have_spare_ = false;
  }
  uint64_t NextU64() {
    const uint64_t result = Rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = Rotl(s_[3], 45);
    return result;
  }
  // Uniform in [0, 1), 53 random bits.
  double Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller, both values used).
  double Normal() {
    if (have_spare_) {
      have_spare_ = false;
      return spare_;
    }
    double u1 = Uniform();
    while (u1 <= 0.0) u1 = Uniform();
    const double u2 = Uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 6.283185307179586 * u2;
    spare_ = r * std::sin(a);
    have_spare_ = true;
    return r * std::cos(a);
  }

 private:
  static uint64_t Rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
  double spare_ = 0;
  bool have_spare_ = false;
};

}  // namespace hrlq

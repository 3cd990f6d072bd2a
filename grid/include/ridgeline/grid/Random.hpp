#pragma once

#include <cmath>
#include <cstdint>

namespace ridgeline {

/**
 * A small seeded generator (SplitMix64, Steele et al. 2014) with its own uniform and normal
 * draws, so that seeded data are the same with every compiler and standard library (std::
 * distributions are implementation-defined).
 */
class Random {
 public:
  explicit Random(std::uint64_t seed) : state_(seed) {}

  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  //! Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  //! Uniform integer in [lo, hi].
  int uniform_int(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(static_cast<std::int64_t>(hi) - lo + 1));
  }
  //! Standard normal (Box-Muller).
  double normal() {
    double u = uniform();
    while (u <= 0.0) {
      u = uniform();
    }
    constexpr double kTwoPi = 6.283185307179586;
    return std::sqrt(-2.0 * std::log(u)) * std::cos(kTwoPi * uniform());
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::uint64_t state_;
};

}  // namespace ridgeline

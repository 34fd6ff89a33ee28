#pragma once
// Seeded, reproducible random numbers for the DEM preparation (placement, base).
// std::mt19937_64 with an explicit 53-bit mapping to [0, 1), so that the same seed gives
// the same numbers with any standard library. The state serialises to text for checkpoints.
#include <cstdint>
#include <random>
#include <string>

namespace granrt::dem {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) : gen_(seed) {}
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(gen_() >> 11) * 0x1.0p-53; }
  /// Uniform in [a, b).
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Engine state as text (std::mt19937_64 stream format).
  std::string state() const;
  /// Restore a state written by state(); throws RunError on malformed text.
  void set_state(const std::string& s);

 private:
  std::mt19937_64 gen_;
};

}  // namespace granrt::dem

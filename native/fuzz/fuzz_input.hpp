#pragma once
// Turns a fuzzer's bytes into structured input. Reads past the end return zeros, so every
// byte string is a valid input. Coordinates come from a small grid most of the time, so that
// collinear runs, repeated points, shared faces and touching shapes are common, and now and
// then from a special value (NaN, ±inf, huge, tiny, denormal).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

namespace coremorph::fuzz {

class FuzzInput {
 public:
  FuzzInput(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  bool empty() const { return pos_ >= size_; }
  std::size_t remaining() const { return pos_ < size_ ? size_ - pos_ : 0; }

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint16_t u16() { return std::uint16_t(byte() | (byte() << 8)); }
  /// An integer in [0, n).
  int below(int n) { return n <= 1 ? 0 : int(u16() % unsigned(n)); }

  /// A coordinate: grid steps of `unit` in [-8, 8]·unit, or a special value (1 in 32).
  double coordinate(double unit) {
    std::uint8_t b = byte();
    if ((b & 0x1f) == 0x1f) return special(byte());
    return unit * (double(int(b) - 128) / 16.0 + double(byte() % 16) / 4096.0);
  }

  /// A relative noise level 1e-5 … 1e-15 (one decade per step), or 0 (1 in 12).
  double noise_level() {
    const int k = below(12);
    return k == 11 ? 0.0 : std::pow(10.0, -5.0 - k);
  }

  /// A scale for a whole input: 1 most of the time, else 1e-9 … 1e9.
  double scale() {
    static const double scales[] = {1.0, 1.0, 1.0, 1.0, 1e-9, 1e-6, 1e-3, 1e3, 1e6, 1e9};
    return scales[byte() % 10];
  }

 private:
  static double special(std::uint8_t which) {
    switch (which % 8) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return -std::numeric_limits<double>::infinity();
      case 3: return 1e300;
      case 4: return -1e300;
      case 5: return 1e-300;
      case 6: return std::numeric_limits<double>::denorm_min();
      default: return 0.0;
    }
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_ = 0;
};

/// Deterministic noise from a seed (SplitMix64): the fuzzer mutates the seed bytes, and a pair
/// stays reproducible from its input file.
class Noise {
 public:
  explicit Noise(std::uint64_t seed) : state_(seed) {}
  /// Uniform in [-1, 1).
  double next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    z ^= z >> 31;
    return double(z >> 11) * 0x1.0p-52 - 1.0;
  }

 private:
  std::uint64_t state_;
};

}  // namespace coremorph::fuzz

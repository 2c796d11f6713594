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

}  // namespace coremorph::fuzz

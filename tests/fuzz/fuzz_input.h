// Reading structured values off a fuzzer's bytes: each call takes what it needs from the front
// and gives zeros once the bytes run out, so every input, however short, is a complete case.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <vector>

namespace truav::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  size_t remaining() const { return size_ - pos_; }

  // Up to n bytes into dst; the rest of dst is zeroed.
  void Bytes(void* dst, size_t n) {
    const size_t k = std::min(n, remaining());
    if (k > 0) std::memcpy(dst, data_ + pos_, k);
    if (k < n) std::memset(static_cast<uint8_t*>(dst) + k, 0, n - k);
    pos_ += k;
  }
  template <class T>
  T Take() {
    T v;
    Bytes(&v, sizeof v);
    return v;
  }
  // A length in [0, max], small ones most often (the fuzzer reaches the interesting sizes).
  uint32_t Length(uint32_t max) {
    const uint8_t b = Take<uint8_t>();
    const uint32_t v = b < 250 ? b : Take<uint32_t>();
    return std::min(v, max);
  }
  // A double that is often special: 0, +-1, a huge value, NaN, infinity, or raw bits.
  double Double() {
    switch (Take<uint8_t>() % 8) {
      case 0:
        return 0.0;
      case 1:
        return 1.0;
      case 2:
        return -1.0;
      case 3:
        return 1e300;
      case 4:
        return std::numeric_limits<double>::quiet_NaN();
      case 5:
        return std::numeric_limits<double>::infinity();
      default:
        return Take<double>();
    }
  }
  std::string Rest() {
    std::string s(reinterpret_cast<const char*>(data_ + pos_), remaining());
    pos_ = size_;
    return s;
  }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace truav::fuzz

#pragma once
// Explicit-endian field writers and readers for the visual datagrams. Private
// to hal/src. Every layout is written field by field at its documented offset,
// never by copying a C struct (padding and byte order are then the layout's,
// not the compiler's).
#include <array>
#include <bit>
#include <cstring>
#include <cstddef>
#include <cstdint>
#include <span>

namespace hsim::hal::bytes {

inline void put_be32(std::byte* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::byte>(v >> (24 - 8 * i));
}
inline void put_be64(std::byte* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::byte>(v >> (56 - 8 * i));
}
inline void put_le16(std::byte* p, std::uint16_t v) noexcept {
  for (int i = 0; i < 2; ++i) p[i] = static_cast<std::byte>(v >> (8 * i));
}
inline void put_le32(std::byte* p, std::uint32_t v) noexcept {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::byte>(v >> (8 * i));
}
inline void put_le64(std::byte* p, std::uint64_t v) noexcept {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<std::byte>(v >> (8 * i));
}
inline void put_be_f32(std::byte* p, double v) noexcept {
  put_be32(p, std::bit_cast<std::uint32_t>(static_cast<float>(v)));
}
inline void put_be_f64(std::byte* p, double v) noexcept { put_be64(p, std::bit_cast<std::uint64_t>(v)); }
inline void put_le_f32(std::byte* p, float v) noexcept { put_le32(p, std::bit_cast<std::uint32_t>(v)); }
inline void put_le_f64(std::byte* p, double v) noexcept { put_le64(p, std::bit_cast<std::uint64_t>(v)); }

inline std::uint16_t get_le16(const std::byte* p) noexcept {
  return static_cast<std::uint16_t>(static_cast<unsigned>(p[0]) | (static_cast<unsigned>(p[1]) << 8));
}
inline std::uint32_t get_le32(const std::byte* p) noexcept {
  std::uint32_t v = 0;
  for (int i = 3; i >= 0; --i) v = (v << 8) | static_cast<std::uint32_t>(p[i]);
  return v;
}
inline std::uint64_t get_le64(const std::byte* p) noexcept {
  std::uint64_t v = 0;
  for (int i = 7; i >= 0; --i) v = (v << 8) | static_cast<std::uint64_t>(p[i]);
  return v;
}
inline double get_le_f64(const std::byte* p) noexcept { return std::bit_cast<double>(get_le64(p)); }

// Sequential little-endian writer and reader over a buffer the caller sized.
class LeWriter {
 public:
  explicit LeWriter(std::byte* p) noexcept : p_(p) {}
  void u16(std::uint16_t v) noexcept {
    put_le16(p_ + n_, v);
    n_ += 2;
  }
  void u32(std::uint32_t v) noexcept {
    put_le32(p_ + n_, v);
    n_ += 4;
  }
  void u64(std::uint64_t v) noexcept {
    put_le64(p_ + n_, v);
    n_ += 8;
  }
  void i64(std::int64_t v) noexcept { u64(static_cast<std::uint64_t>(v)); }
  void f64(double v) noexcept {
    put_le_f64(p_ + n_, v);
    n_ += 8;
  }
  template <std::size_t N>
  void f64s(const std::array<double, N>& a) noexcept {
    for (double v : a) f64(v);
  }
  void raw(const void* src, std::size_t k) noexcept {
    std::memcpy(p_ + n_, src, k);
    n_ += k;
  }
  std::size_t size() const noexcept { return n_; }

 private:
  std::byte* p_;
  std::size_t n_ = 0;
};

class LeReader {
 public:
  explicit LeReader(const std::byte* p) noexcept : p_(p) {}
  std::uint16_t u16() noexcept {
    auto v = get_le16(p_ + n_);
    n_ += 2;
    return v;
  }
  std::uint32_t u32() noexcept {
    auto v = get_le32(p_ + n_);
    n_ += 4;
    return v;
  }
  std::uint64_t u64() noexcept {
    auto v = get_le64(p_ + n_);
    n_ += 8;
    return v;
  }
  std::int64_t i64() noexcept { return static_cast<std::int64_t>(u64()); }
  double f64() noexcept {
    auto v = get_le_f64(p_ + n_);
    n_ += 8;
    return v;
  }
  template <std::size_t N>
  void f64s(std::array<double, N>& a) noexcept {
    for (double& v : a) v = f64();
  }
  void raw(void* dst, std::size_t k) noexcept {
    std::memcpy(dst, p_ + n_, k);
    n_ += k;
  }
  void skip(std::size_t k) noexcept { n_ += k; }

 private:
  const std::byte* p_;
  std::size_t n_ = 0;
};

}  // namespace hsim::hal::bytes

// Test-side view of raw datagram bytes, written independently of the codec: explicit
// little-endian assembly, plus a record of which bytes a test has looked at, so a golden test can
// prove it checked every byte of the layout.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace safedoor::fri::test {

class WireReader {
 public:
  WireReader(const std::uint8_t* data, std::size_t size) : data_(data), seen_(size, false) {}

  std::uint16_t u16(std::size_t off) {
    mark(off, 2);
    return static_cast<std::uint16_t>(data_[off] | (data_[off + 1] << 8));
  }
  std::uint32_t u32(std::size_t off) {
    mark(off, 4);
    return static_cast<std::uint32_t>(data_[off]) | (static_cast<std::uint32_t>(data_[off + 1]) << 8) |
           (static_cast<std::uint32_t>(data_[off + 2]) << 16) |
           (static_cast<std::uint32_t>(data_[off + 3]) << 24);
  }
  std::int32_t i32(std::size_t off) { return static_cast<std::int32_t>(u32(off)); }
  float f32(std::size_t off) {
    const std::uint32_t bits = u32(off);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  void skip(std::size_t off, std::size_t n) { mark(off, n); }

  // Offsets of bytes no accessor has read.
  std::vector<std::size_t> unread() const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < seen_.size(); ++i)
      if (!seen_[i]) out.push_back(i);
    return out;
  }

 private:
  void mark(std::size_t off, std::size_t n) {
    for (std::size_t i = off; i < off + n && i < seen_.size(); ++i) seen_[i] = true;
  }
  const std::uint8_t* data_;
  std::vector<bool> seen_;
};

class WireWriter {
 public:
  explicit WireWriter(std::uint8_t* data) : data_(data) {}
  void u16(std::size_t off, std::uint16_t v) {
    data_[off] = static_cast<std::uint8_t>(v & 0xff);
    data_[off + 1] = static_cast<std::uint8_t>(v >> 8);
  }
  void u32(std::size_t off, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) data_[off + i] = static_cast<std::uint8_t>((v >> (8 * i)) & 0xff);
  }
  void i32(std::size_t off, std::int32_t v) { u32(off, static_cast<std::uint32_t>(v)); }
  void f32(std::size_t off, float f) {
    std::uint32_t bits;
    std::memcpy(&bits, &f, 4);
    u32(off, bits);
  }

 private:
  std::uint8_t* data_;
};

}  // namespace safedoor::fri::test

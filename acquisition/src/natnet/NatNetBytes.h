#pragma once
// Little-endian reading and writing of NatNet payloads, private to the decoder and encoder. The
// reader never reads past its end and never sizes anything by a count it has not checked against
// the bytes left: a count of N elements of at least B bytes each is refused unless N * B bytes
// remain, so a packet can ask for no more memory than its own length.
#include <cstdint>
#include <cstring>
#include <span>
#include <string>
#include <vector>

#include "aspace/acquisition/natnet/NatNetError.h"
#include "aspace/acquisition/natnet/NatNetMessages.h"

namespace aspace::acquisition::natnet::detail {

class PacketReader {
 public:
  /// `payload` excludes the 4-byte header; offsets in messages count from the packet's first byte.
  PacketReader(std::span<const std::uint8_t> payload, std::uint16_t id, Version version)
      : data_(payload.data()), end_(payload.size()), id_(id), version_(version) {}

  std::size_t offset() const { return at_; }
  std::size_t remaining() const { return end_ - at_; }
  const Version& version() const { return version_; }

  [[noreturn]] void fail(const std::string& what) const { failAt(at_, what); }
  /// Fails naming the byte `offset` (of the payload) where the offending value began.
  [[noreturn]] void failAt(std::size_t offset, const std::string& what) const {
    throw NatNetError(messageName(id_) + " (NatNet " + std::to_string(version_.major()) + "." +
                      std::to_string(version_.minor()) + "), byte " + std::to_string(offset + Protocol::kHeaderBytes) +
                      ": " + what);
  }
  void need(std::size_t n, const char* what) const {
    if (remaining() < n)
      fail(std::string(what) + ": expected " + std::to_string(n) + " bytes, " + std::to_string(remaining()) + " left");
  }

  std::uint8_t u8(const char* what) {
    need(1, what);
    return data_[at_++];
  }
  std::uint16_t u16(const char* what) {
    need(2, what);
    const std::uint16_t v = static_cast<std::uint16_t>(data_[at_] | (data_[at_ + 1] << 8));
    at_ += 2;
    return v;
  }
  std::int16_t i16(const char* what) { return static_cast<std::int16_t>(u16(what)); }
  std::uint32_t u32(const char* what) {
    need(4, what);
    const std::uint32_t v = std::uint32_t(data_[at_]) | (std::uint32_t(data_[at_ + 1]) << 8) |
                            (std::uint32_t(data_[at_ + 2]) << 16) | (std::uint32_t(data_[at_ + 3]) << 24);
    at_ += 4;
    return v;
  }
  std::int32_t i32(const char* what) { return static_cast<std::int32_t>(u32(what)); }
  std::uint64_t u64(const char* what) {
    const std::uint64_t lo = u32(what);
    const std::uint64_t hi = u32(what);
    return lo | (hi << 32);
  }
  float f32(const char* what) {
    const std::uint32_t bits = u32(what);
    float v;
    std::memcpy(&v, &bits, 4);
    return v;
  }
  double f64(const char* what) {
    const std::uint64_t bits = u64(what);
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  Vec3 vec3(const char* what) {
    need(12, what);
    Vec3 v;
    v.x = f32(what), v.y = f32(what), v.z = f32(what);
    return v;
  }
  Quat quat(const char* what) {
    need(16, what);
    Quat q;
    q.x = f32(what), q.y = f32(what), q.z = f32(what), q.w = f32(what);
    return q;
  }
  /// A NUL-terminated string (the NUL is consumed, not stored).
  void string(std::string& out, const char* what) {
    const void* nul = remaining() ? std::memchr(data_ + at_, 0, remaining()) : nullptr;
    if (!nul) fail(std::string(what) + ": expected a NUL-terminated string, found " + std::to_string(remaining()) +
                   " bytes without a NUL");
    const std::size_t n = static_cast<const std::uint8_t*>(nul) - (data_ + at_);
    out.assign(reinterpret_cast<const char*>(data_ + at_), n);
    at_ += n + 1;
  }
  /// An int32 count of elements of at least `min_bytes_each` bytes: refused when negative or when
  /// the bytes left cannot hold that many.
  std::size_t count(const char* what, std::size_t min_bytes_each) {
    const std::size_t start = at_;
    const std::int32_t n = i32(what);
    if (n < 0) failAt(start, std::string(what) + ": expected a count >= 0, found " + std::to_string(n));
    if (min_bytes_each > 0 && static_cast<std::uint64_t>(n) * min_bytes_each > remaining())
      failAt(start, std::string(what) + " " + std::to_string(n) + " needs at least " +
           std::to_string(static_cast<std::uint64_t>(n) * min_bytes_each) + " bytes, " + std::to_string(remaining()) +
           " left");
    return static_cast<std::size_t>(n);
  }
  void bytes(std::size_t n, std::vector<std::uint8_t>& out, const char* what) {
    need(n, what);
    out.assign(data_ + at_, data_ + at_ + n);
    at_ += n;
  }
  void rest(std::vector<std::uint8_t>& out) {
    out.assign(data_ + at_, data_ + end_);
    at_ = end_;
  }
  void raw(void* out, std::size_t n, const char* what) {
    need(n, what);
    std::memcpy(out, data_ + at_, n);
    at_ += n;
  }

  /// NatNet 4.1 sections begin with their size: the reader ends there until leave().
  std::size_t enter(std::size_t bytes, const char* what) {
    need(bytes, what);
    const std::size_t outer = end_;
    end_ = at_ + bytes;
    return outer;
  }
  /// Back to the outer end; the section must have been read exactly.
  void leave(std::size_t outer, const char* what) {
    if (at_ != end_)
      fail(std::string(what) + ": the section's size says " + std::to_string(remaining()) + " more bytes than its contents");
    end_ = outer;
  }

 private:
  const std::uint8_t* data_;
  std::size_t end_;
  std::size_t at_ = 0;
  std::uint16_t id_;
  Version version_;
};

class PacketWriter {
 public:
  explicit PacketWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  std::size_t size() const { return out_.size(); }
  void u8(std::uint8_t v) { out_.push_back(v); }
  void u16(std::uint16_t v) {
    out_.push_back(static_cast<std::uint8_t>(v));
    out_.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  void i16(std::int16_t v) { u16(static_cast<std::uint16_t>(v)); }
  void u32(std::uint32_t v) {
    for (int k = 0; k < 4; ++k) out_.push_back(static_cast<std::uint8_t>(v >> (8 * k)));
  }
  void i32(std::int32_t v) { u32(static_cast<std::uint32_t>(v)); }
  void u64(std::uint64_t v) {
    u32(static_cast<std::uint32_t>(v));
    u32(static_cast<std::uint32_t>(v >> 32));
  }
  void f32(float v) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    u32(bits);
  }
  void f64(double v) {
    std::uint64_t bits;
    std::memcpy(&bits, &v, 8);
    u64(bits);
  }
  void vec3(const Vec3& v) { f32(v.x), f32(v.y), f32(v.z); }
  void quat(const Quat& q) { f32(q.x), f32(q.y), f32(q.z), f32(q.w); }
  void string(const std::string& s) {
    out_.insert(out_.end(), s.begin(), s.end());
    out_.push_back(0);
  }
  void count(std::size_t n) { i32(static_cast<std::int32_t>(n)); }
  void bytes(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    out_.insert(out_.end(), b, b + n);
  }
  void bytes(const std::vector<std::uint8_t>& b) { out_.insert(out_.end(), b.begin(), b.end()); }
  /// Reserves an int32 to be filled by patchSize(): NatNet 4.1 section sizes.
  std::size_t sizePlaceholder() {
    const std::size_t at = out_.size();
    u32(0);
    return at;
  }
  void patchSize(std::size_t at) {
    const std::uint32_t n = static_cast<std::uint32_t>(out_.size() - at - 4);
    for (int k = 0; k < 4; ++k) out_[at + k] = static_cast<std::uint8_t>(n >> (8 * k));
  }
  void patchU16(std::size_t at, std::uint16_t v) {
    out_[at] = static_cast<std::uint8_t>(v);
    out_[at + 1] = static_cast<std::uint8_t>(v >> 8);
  }

 private:
  std::vector<std::uint8_t>& out_;
};

}  // namespace aspace::acquisition::natnet::detail

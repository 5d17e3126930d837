#pragma once
// C3dNumberDecoder — turns the raw bytes of a C3D file into numbers for the file's processor type.
// Intel: little-endian integers, IEEE floats. DEC (VAX): little-endian integers, DEC F-floats
// (16-bit halves swapped, exponent biased by 2 more than IEEE). SGI/MIPS: big-endian, IEEE floats.
#include <cstdint>
#include <cstring>

namespace aspace::acquisition {

/// Processor type as stored in byte 4 of the parameter section (83 + type).
enum class C3dProcessor : std::uint8_t { intel = 84, dec = 85, mips = 86 };

/// Decodes 16-bit integers and 32-bit floats stored in the byte order and float format of `P`.
/// Static inline functions so the point-data loop can be specialised per processor.
template <C3dProcessor P>
struct C3dDecode {
  static std::uint16_t uint16(const std::uint8_t* b) {
    if constexpr (P == C3dProcessor::mips) return static_cast<std::uint16_t>((b[0] << 8) | b[1]);
    else return static_cast<std::uint16_t>(b[0] | (b[1] << 8));
  }
  static std::int16_t int16(const std::uint8_t* b) { return static_cast<std::int16_t>(uint16(b)); }
  static float float32(const std::uint8_t* b) {
    std::uint32_t w;
    if constexpr (P == C3dProcessor::intel) {
      w = std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
    } else if constexpr (P == C3dProcessor::mips) {
      w = std::uint32_t(b[3]) | std::uint32_t(b[2]) << 8 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[0]) << 24;
    } else {
      // DEC F-float: the two 16-bit words are swapped relative to IEEE; the exponent is 2 higher
      // (bias 128 and hidden bit at 0.5 instead of 1). Exponent 0 is zero on DEC.
      w = std::uint32_t(b[2]) | std::uint32_t(b[3]) << 8 | std::uint32_t(b[0]) << 16 | std::uint32_t(b[1]) << 24;
      const std::uint32_t exponent = (w >> 23) & 0xFFu;
      if (exponent == 0) return 0.0f;
      if (exponent > 2) {
        w -= 2u << 23;  // exact: subtracting 2 from the exponent divides by 4
      } else {
        float f;
        std::memcpy(&f, &w, 4);
        return f / 4.0f;  // result is subnormal; let the FPU round it
      }
    }
    float f;
    std::memcpy(&f, &w, 4);
    return f;
  }
};

/// Run-time wrapper over C3dDecode for code outside the hot loop (header, parameters).
class C3dNumberDecoder {
 public:
  explicit C3dNumberDecoder(C3dProcessor processor) : processor_(processor) {}
  C3dProcessor processor() const { return processor_; }
  std::uint16_t uint16(const std::uint8_t* b) const;
  std::int16_t int16(const std::uint8_t* b) const { return static_cast<std::int16_t>(uint16(b)); }
  float float32(const std::uint8_t* b) const;
  /// "intel", "dec" or "mips".
  static const char* name(C3dProcessor processor);

 private:
  C3dProcessor processor_;
};

}  // namespace aspace::acquisition

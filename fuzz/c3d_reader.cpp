// libFuzzer target: C3dReader::read on arbitrary bytes must either return a Recording or throw
// ReadError; anything else (crash, sanitizer report, other exception, hang) is a bug.
#include <cstddef>
#include <cstdint>
#include <span>

#include "aspace/acquisition/C3dReader.h"
#include "aspace/acquisition/ReadError.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const aspace::acquisition::Recording r =
        aspace::acquisition::C3dReader::read(std::span<const std::uint8_t>(data, size), "fuzz-input");
    // Touch the result so a layout inconsistency shows up under ASan.
    volatile double sink = 0;
    if (r.markers.positions.size() > 0) sink = r.markers.positions(r.markers.positions.rows() - 1, r.markers.positions.cols() - 1);
    if (static_cast<std::size_t>(r.markers.labels.size()) != static_cast<std::size_t>(r.markers.missing.cols())) __builtin_trap();
    (void)sink;
  } catch (const aspace::acquisition::ReadError&) {
  }
  return 0;
}

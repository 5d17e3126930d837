// libFuzzer target for the text readers. Byte 0 picks the parser, the rest is the file text:
//   0 -> TrcReader::parse, 1 -> BvhReader::parse,
//   2 -> AsfSkeleton::parse on the text before the first NUL, AmcReader::parse on the rest.
// A ReadError is the expected answer to bad input; any other exception, crash, hang or
// sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "aspace/acquisition/AmcReader.h"
#include "aspace/acquisition/AsfSkeleton.h"
#include "aspace/acquisition/BvhReader.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TrcReader.h"

using namespace aspace::acquisition;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    switch (data[0] % 3) {
      case 0: TrcReader::parse(text, "fuzz.trc"); break;
      case 1: BvhReader::parse(text, "fuzz.bvh"); break;
      default: {
        const auto split = text.find('\0');
        const AsfSkeleton skeleton = AsfSkeleton::parse(text.substr(0, split), "fuzz.asf");
        AmcReader::parse(split == std::string_view::npos ? std::string_view() : text.substr(split + 1), "fuzz.amc",
                         skeleton);
        break;
      }
    }
  } catch (const ReadError&) {
  }
  return 0;
}

#include "aspace/acquisition/C3dNumberDecoder.h"

namespace aspace::acquisition {

std::uint16_t C3dNumberDecoder::uint16(const std::uint8_t* b) const {
  return processor_ == C3dProcessor::mips ? C3dDecode<C3dProcessor::mips>::uint16(b)
                                          : C3dDecode<C3dProcessor::intel>::uint16(b);
}

float C3dNumberDecoder::float32(const std::uint8_t* b) const {
  switch (processor_) {
    case C3dProcessor::dec: return C3dDecode<C3dProcessor::dec>::float32(b);
    case C3dProcessor::mips: return C3dDecode<C3dProcessor::mips>::float32(b);
    default: return C3dDecode<C3dProcessor::intel>::float32(b);
  }
}

const char* C3dNumberDecoder::name(C3dProcessor processor) {
  switch (processor) {
    case C3dProcessor::dec: return "dec";
    case C3dProcessor::mips: return "mips";
    default: return "intel";
  }
}

}  // namespace aspace::acquisition

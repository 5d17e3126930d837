#pragma once
// NatNetError: a packet that does not follow the NatNet layout, or a NatNet session that cannot
// start. what() names the message and the byte, what was expected and what was found:
// "FrameOfData (NatNet 3.0), byte 130: labelled marker count 70000 needs 1820000 bytes, 190 left".
#include <cstddef>
#include <stdexcept>
#include <string>

namespace aspace::acquisition::natnet {

class NatNetError : public std::runtime_error {
 public:
  explicit NatNetError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace aspace::acquisition::natnet

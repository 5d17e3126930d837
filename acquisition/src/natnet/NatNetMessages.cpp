#include "aspace/acquisition/natnet/NatNetMessages.h"

#include <algorithm>
#include <cstring>

namespace aspace::acquisition::natnet {

std::string Sender::name() const {
  const auto end = std::find(name_field.begin(), name_field.end(), '\0');
  return std::string(name_field.begin(), end);
}

void Sender::setName(const std::string& name) {
  name_field.fill('\0');
  std::memcpy(name_field.data(), name.data(), std::min(name.size(), name_field.size() - 1));
}

}  // namespace aspace::acquisition::natnet

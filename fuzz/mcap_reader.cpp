// Fuzzes McapReader: any bytes opened as an MCAP file must give a SessionError or a checked file
// whose messages can all be visited — never a crash, a hang or an allocation sized by a length field.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "aspace/replay/McapReader.h"
#include "aspace/replay/SessionError.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = ::memfd_create("mcap", 0);
  if (fd < 0) return 0;
  if (size > 0 && ::write(fd, data, size) != static_cast<ssize_t>(size)) {
    ::close(fd);
    return 0;
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    aspace::replay::McapReader reader(path);
    std::size_t n = 0;
    for (const auto& m : reader.messages()) n += m.data.size() + reader.channels().at(m.channel).topic.size();
    for (const auto& a : reader.attachments()) n += a.data.size();
    (void)n;
  } catch (const aspace::replay::SessionError&) {
  }
  ::close(fd);
  return 0;
}

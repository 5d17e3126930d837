// Fuzzes SessionFile: any bytes opened as a session file must give a SessionError or a readable
// file whose records can all be visited — never a crash, a hang or an allocation sized by a count —
// and a file that repair() accepts must open clean afterwards.
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <string>

#include "aspace/replay/SessionError.h"
#include "aspace/replay/SessionFile.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const int fd = ::memfd_create("session", 0);
  if (fd < 0) return 0;
  if (size > 0 && ::write(fd, data, size) != static_cast<ssize_t>(size)) {
    ::close(fd);
    return 0;
  }
  const std::string path = "/proc/self/fd/" + std::to_string(fd);
  try {
    aspace::replay::SessionFile file(path);
    file.verify();
    std::size_t n = 0;
    file.forEach([&](const aspace::replay::RecordView& r) {
      n += r.body.size();
      return true;
    });
    (void)file.attachment(1);
  } catch (const aspace::replay::SessionError&) {
  }
  // Repair whatever opened, then the repaired file must open clean (corrupt records may remain).
  try {
    aspace::replay::SessionFile::repair(path);
    aspace::replay::SessionFile again(path);
    if (!again.closedCleanly()) __builtin_trap();
  } catch (const aspace::replay::SessionError&) {
  }
  ::close(fd);
  return 0;
}

#include "aspace/base/RegularFile.h"

#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

namespace aspace::base {

const char* RegularFile::kindOf(unsigned mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISREG(mode)) return "a regular file";
  return "not a regular file";
}

RegularFile::RegularFile(const std::string& path) : path_(path) {
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer. It changes nothing
  // for a regular file, and anything else is refused below before a byte is read.
  fd_ = UniqueFd(::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY));
  if (!fd_.valid()) throw FileError(path, errno == ENOENT ? std::string("no such file") : std::string("cannot open: ") + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd_.get(), &st) != 0) throw FileError(path, std::string("cannot stat: ") + std::strerror(errno));
  if (!S_ISREG(st.st_mode)) throw FileError(path, std::string("is ") + kindOf(st.st_mode) + ", expected a regular file");
  size_ = static_cast<std::uint64_t>(st.st_size);
}


std::string RegularFile::readAll(std::uint64_t max_bytes, std::string_view what) const {
  if (size_ > max_bytes)
    throw FileError(path_, std::to_string(size_) + " bytes, more than the " + std::to_string(max_bytes) +
                               "-byte limit for a " + std::string(what) + "; refusing to read it");
  std::string bytes(static_cast<std::size_t>(size_), '\0');
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::pread(fd_.get(), bytes.data() + done, bytes.size() - done, static_cast<off_t>(done));
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw FileError(path_, "read failed after " + std::to_string(done) + " bytes: " + std::strerror(errno));
    if (n == 0) break;  // shrank since fstat: what is there is the file
    done += static_cast<std::size_t>(n);
  }
  bytes.resize(done);
  return bytes;
}

std::string RegularFile::read(const std::string& path, std::uint64_t max_bytes, std::string_view what) {
  return RegularFile(path).readAll(max_bytes, what);
}

}  // namespace aspace::base

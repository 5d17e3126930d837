#pragma once
// RegularFile: a user-named file opened for reading only when it is a regular file. The open never
// blocks (O_NONBLOCK, so a FIFO with no writer cannot stall it) and a FIFO, a device (/dev/zero),
// a socket or a directory is refused by fstat before a byte is read; reading the whole file is
// bounded by a limit the caller states. Every reader of a file a user names goes through it, so
// none of them can hang on a FIFO or read without bound.
#include <cstdint>
#include <string>
#include <string_view>

#include "aspace/base/FileError.h"
#include "aspace/base/UniqueFd.h"

namespace aspace::base {

class RegularFile {
 public:
  /// Opens `path`. Throws FileError(path, reason) when it cannot be opened or is not a regular file
  /// (the reason names what it is: directory, FIFO, character device ...).
  explicit RegularFile(const std::string& path);
  RegularFile(RegularFile&& other) noexcept = default;
  RegularFile& operator=(RegularFile&&) = delete;
  RegularFile(const RegularFile&) = delete;
  RegularFile& operator=(const RegularFile&) = delete;

  int fd() const { return fd_.get(); }
  /// Size when opened (fstat).
  std::uint64_t size() const { return size_; }
  const std::string& path() const { return path_; }

  /// The whole file. Throws FileError when it is larger than max_bytes (`what` names what the file
  /// was expected to be, e.g. "recording") or a read fails.
  std::string readAll(std::uint64_t max_bytes, std::string_view what) const;
  /// RegularFile(path).readAll(max_bytes, what).
  static std::string read(const std::string& path, std::uint64_t max_bytes, std::string_view what);

  /// "directory", "FIFO", "character device", ... for a stat mode.
  static const char* kindOf(unsigned mode);

 private:
  std::string path_;
  UniqueFd fd_;
  std::uint64_t size_ = 0;
};

}  // namespace aspace::base

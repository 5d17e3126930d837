#pragma once
// aspace::base — building blocks with no domain knowledge that every room may use: reading
// user-named files only when they are regular files and only up to a size limit (RegularFile),
// descriptors and maps released on every path (UniqueFd, FileMapping), CRC-32C (Crc32c) and UTF-8
// checking (Utf8). May use: the standard library and POSIX only.
//
// FileError: a file that cannot be opened, read or written. what() is "FILE: reason". The one base
// of the file errors: the rooms above derive their own typed error from it (acquisition::ReadError,
// model::ModelFileError, replay::SessionError), so `catch (const base::FileError&)` takes any of them.
#include <stdexcept>
#include <string>

namespace aspace::base {

class FileError : public std::runtime_error {
 public:
  FileError(std::string file, std::string reason)
      : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

}  // namespace aspace::base

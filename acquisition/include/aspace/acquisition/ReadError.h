#pragma once
#include <stdexcept>
#include <string>

namespace aspace::acquisition {

/// A recording that cannot be read. what() is "FILE: reason", reason saying what was expected
/// and what was found.
class ReadError : public std::runtime_error {
 public:
  ReadError(std::string file, std::string reason)
      : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

}  // namespace aspace::acquisition

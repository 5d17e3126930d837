#pragma once
// aspace::model — the error of a model file that cannot be written or read.
#include <stdexcept>
#include <string>

namespace aspace::model {

/// what() is "FILE: reason", reason saying what was expected and what was found.
class ModelFileError : public std::runtime_error {
 public:
  ModelFileError(std::string file, std::string reason)
      : std::runtime_error(file + ": " + reason), file_(std::move(file)), reason_(std::move(reason)) {}
  const std::string& file() const { return file_; }
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  std::string reason_;
};

}  // namespace aspace::model

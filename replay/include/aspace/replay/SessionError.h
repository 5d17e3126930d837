#pragma once
// SessionError: a session file that cannot be created, written or read. what() is "FILE: reason".
#include <stdexcept>
#include <string>

namespace aspace::replay {

class SessionError : public std::runtime_error {
 public:
  SessionError(const std::string& file, const std::string& reason)
      : std::runtime_error(file + ": " + reason), file_(file) {}
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

}  // namespace aspace::replay

#pragma once
// FileMapping: a read-only, private memory map of a whole open file, unmapped exactly once when
// it goes out of scope (move-only). The descriptor may be closed once the mapping exists.
#include <cstdint>
#include <string>

namespace aspace::base {

class FileMapping {
 public:
  FileMapping() = default;
  /// Maps `size` bytes of `fd` from offset 0; nothing for size 0. Throws FileError(path, "cannot
  /// map: ...") when the system refuses.
  FileMapping(int fd, std::uint64_t size, const std::string& path);
  ~FileMapping();
  FileMapping(FileMapping&& other) noexcept;
  FileMapping& operator=(FileMapping&& other) noexcept;
  FileMapping(const FileMapping&) = delete;
  FileMapping& operator=(const FileMapping&) = delete;

  const std::uint8_t* data() const { return data_; }
  std::uint64_t size() const { return size_; }

 private:
  void unmap();
  const std::uint8_t* data_ = nullptr;
  std::uint64_t size_ = 0;
};

}  // namespace aspace::base

#pragma once
// C3dParameters — the parameter section of a C3D file (groups such as POINT, ANALOG, EVENT, TRIAL)
// decoded into named, typed values. Every count and size in the section is checked against the
// bytes actually present before anything is allocated.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/acquisition/C3dNumberDecoder.h"

namespace aspace::acquisition {

/// One parameter: GROUP:NAME, its C3D type and dimensions, its values decoded.
struct C3dParameter {
  enum Type : std::int8_t { character = -1, byte = 1, integer = 2, real = 4 };
  std::string group;  ///< upper case
  std::string name;   ///< upper case
  Type type = byte;
  std::vector<int> dims;
  std::vector<double> numbers;       ///< byte/integer/real values in storage order (int16 signed)
  std::vector<std::string> strings;  ///< character arrays: one string per column (dims[0] chars), trimmed

  /// Value `i` of a numeric parameter reinterpreted as unsigned 16-bit (counts above 32767).
  double unsignedNumber(std::size_t i) const {
    const double v = numbers.at(i);
    return (type == integer && v < 0) ? v + 65536.0 : v;
  }
};

/// All parameters of a file.
class C3dParameters {
 public:
  /// Parses `section` (starting at the 4-byte parameter header). `declared_end` is the byte count the
  /// header's block count allows; records beyond it are read with a warning. Throws ReadError(file, ...)
  /// when the section cannot be decoded at all; tolerable damage goes into `warnings`.
  void parse(std::span<const std::uint8_t> section, std::size_t declared_end, const C3dNumberDecoder& decoder,
             const std::string& file, std::vector<std::string>& warnings);

  /// The parameter GROUP:NAME (case-insensitive), or nullptr.
  const C3dParameter* find(std::string_view group, std::string_view name) const;
  /// First value of a numeric parameter, or `fallback` when absent/empty/not numeric.
  double number(std::string_view group, std::string_view name, double fallback) const;
  /// Strings of a character parameter (empty when absent).
  std::vector<std::string> strings(std::string_view group, std::string_view name) const;
  bool hasGroup(std::string_view group) const;
  const std::vector<C3dParameter>& all() const { return parameters_; }

 private:
  void addGroup(int id, const std::string& name);  ///< the first name given to an id stands
  std::string groupName(int id) const;             ///< "GROUP<id>" when no group record names it
  std::vector<C3dParameter> parameters_;
  std::vector<std::pair<int, std::string>> groups_;  // id -> name
};

}  // namespace aspace::acquisition

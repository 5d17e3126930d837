#pragma once
// CsvTable: one CSV file written row by row with RFC 4180 quoting (a field holding a comma, a double
// quote, CR or LF is enclosed in double quotes, its quotes doubled; lines end in LF). Every row must
// have exactly the header's field count: a row that does not is a programming error and throws
// std::logic_error before anything of it is written, so no file can hold a ragged row.
#include <cstdint>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::replay {

class CsvTable {
 public:
  /// Creates `path` and writes the header. Throws std::runtime_error naming the file.
  CsvTable(const std::string& path, const std::vector<std::string>& header);

  CsvTable& text(std::string_view v);
  CsvTable& number(double v);     ///< %.17g (exact round trip); NaN -> empty
  CsvTable& number(float v);      ///< %.9g (exact round trip); NaN -> empty
  CsvTable& integer(std::int64_t v);
  CsvTable& unsignedInteger(std::uint64_t v);
  CsvTable& empty() { return text({}); }
  /// Ends the row. Throws std::logic_error when it has another field count than the header.
  void endRow();

  std::size_t columns() const { return columns_; }
  std::uint64_t rows() const { return rows_; }
  /// Flushes; throws std::runtime_error naming the file when anything failed to write.
  void finish();

  /// `v` quoted as RFC 4180 requires (unchanged when it needs no quotes).
  static std::string quote(std::string_view v);

 private:
  std::string path_;
  std::ofstream out_;
  std::string row_;
  std::size_t columns_ = 0;
  std::size_t fields_ = 0;
  std::uint64_t rows_ = 0;
};

}  // namespace aspace::replay

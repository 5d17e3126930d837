#pragma once
// StorageWriter: an OpenSim storage file (.mot/.sto): the table's name, version=1, nRows, nColumns
// (the time column included), inDegrees, endheader, then a tab-separated line of column labels and
// one line per row. Numbers with 17 significant digits (exact doubles); NaN as "NaN".
#include <string>
#include <vector>

namespace aspace::acquisition {

struct StorageTable {
  std::string name;                       ///< first header line
  std::vector<std::string> columns;       ///< the first is "time"
  std::vector<std::vector<double>> rows;  ///< each has columns.size() values
  bool in_degrees = false;
};

class StorageWriter {
 public:
  /// Throws std::invalid_argument when a row's length differs from the columns', or a label holds
  /// a tab or a line break.
  static std::string encode(const StorageTable& table);
  /// Throws std::runtime_error naming the file on I/O failure.
  static void write(const StorageTable& table, const std::string& path);
};

}  // namespace aspace::acquisition

#include "aspace/acquisition/StorageWriter.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace aspace::acquisition {

std::string StorageWriter::encode(const StorageTable& t) {
  for (const auto& c : t.columns)
    if (c.empty() || c.find_first_of("\t\r\n") != std::string::npos)
      throw std::invalid_argument(t.name + ": storage column label '" + c + "' is empty or holds a tab or line break");
  std::string out = t.name + "\nversion=1\nnRows=" + std::to_string(t.rows.size()) + "\nnColumns=" +
                    std::to_string(t.columns.size()) + "\ninDegrees=" + (t.in_degrees ? "yes" : "no") + "\nendheader\n";
  for (std::size_t i = 0; i < t.columns.size(); ++i) out += (i ? "\t" : "") + t.columns[i];
  out += "\n";
  char buf[40];
  for (std::size_t r = 0; r < t.rows.size(); ++r) {
    const auto& row = t.rows[r];
    if (row.size() != t.columns.size())
      throw std::invalid_argument(t.name + ": storage row " + std::to_string(r) + " has " + std::to_string(row.size()) +
                                  " values, expected " + std::to_string(t.columns.size()));
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (std::isnan(row[i])) std::snprintf(buf, sizeof buf, "NaN");
      else std::snprintf(buf, sizeof buf, "%.17g", row[i]);
      out += (i ? "\t" : "");
      out += buf;
    }
    out += "\n";
  }
  return out;
}

void StorageWriter::write(const StorageTable& table, const std::string& path) {
  const std::string text = encode(table);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create storage file");
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace aspace::acquisition

#include "aspace/replay/CsvTable.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace aspace::replay {

CsvTable::CsvTable(const std::string& path, const std::vector<std::string>& header)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(path + ": cannot create");
  for (const auto& h : header) text(h);
  columns_ = header.size();
  endRow();
  rows_ = 0;  // the header is not a row of data
}

std::string CsvTable::quote(std::string_view v) {
  if (v.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(v);
  std::string q;
  q.reserve(v.size() + 2);
  q.push_back('"');
  for (char c : v) {
    if (c == '"') q.push_back('"');
    q.push_back(c);
  }
  q.push_back('"');
  return q;
}

CsvTable& CsvTable::text(std::string_view v) {
  if (fields_++ > 0) row_.push_back(',');
  if (v.find_first_of(",\"\r\n") == std::string_view::npos) row_.append(v);
  else row_.append(quote(v));
  return *this;
}

CsvTable& CsvTable::number(double v) {
  if (std::isnan(v)) return text({});
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return text(buf);
}

CsvTable& CsvTable::number(float v) {
  if (std::isnan(v)) return text({});
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", static_cast<double>(v));
  return text(buf);
}

CsvTable& CsvTable::integer(std::int64_t v) { return text(std::to_string(v)); }
CsvTable& CsvTable::unsignedInteger(std::uint64_t v) { return text(std::to_string(v)); }

void CsvTable::endRow() {
  if (columns_ != 0 && fields_ != columns_) {
    const std::size_t found = fields_;
    row_.clear();
    fields_ = 0;
    throw std::logic_error(path_ + ": row of " + std::to_string(found) + " fields, header has " + std::to_string(columns_));
  }
  row_.push_back('\n');
  out_.write(row_.data(), static_cast<std::streamsize>(row_.size()));
  row_.clear();
  fields_ = 0;
  ++rows_;
}

void CsvTable::finish() {
  out_.flush();
  if (!out_) throw std::runtime_error(path_ + ": write failed");
}

}  // namespace aspace::replay

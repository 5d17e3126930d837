#include "aspace/monitor/JsonWriter.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace aspace::monitor {

void JsonWriter::separate() {
  if (after_key_) {
    after_key_ = false;
    return;
  }
  if (!first_[depth_]) out_ += ',';
  first_[depth_] = false;
}

JsonWriter& JsonWriter::open(char c) {
  separate();
  out_ += c;
  if (depth_ + 1 >= static_cast<int>(sizeof first_)) throw std::logic_error("JsonWriter: nested too deep");
  first_[++depth_] = true;
  return *this;
}

JsonWriter& JsonWriter::close(char c) {
  out_ += c;
  --depth_;
  return *this;
}

JsonWriter& JsonWriter::key(std::string_view name) {
  separate();
  escaped(name);
  out_ += ':';
  after_key_ = true;
  return *this;
}

JsonWriter& JsonWriter::number(double x, int decimals) {
  if (!std::isfinite(x)) return null();
  separate();
  char buffer[64];
  auto r = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::fixed, decimals);
  char* end = r.ptr;
  if (decimals > 0) {
    while (end[-1] == '0') --end;
    if (end[-1] == '.') --end;
  }
  std::string_view text(buffer, static_cast<std::size_t>(end - buffer));
  if (text == "-0") text = "0";
  out_ += text;
  return *this;
}

JsonWriter& JsonWriter::integer(std::int64_t x) {
  separate();
  char buffer[24];
  out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
  return *this;
}

JsonWriter& JsonWriter::unsignedInteger(std::uint64_t x) {
  separate();
  char buffer[24];
  out_.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, x).ptr);
  return *this;
}

JsonWriter& JsonWriter::boolean(bool x) {
  separate();
  out_ += x ? "true" : "false";
  return *this;
}

JsonWriter& JsonWriter::null() {
  separate();
  out_ += "null";
  return *this;
}

JsonWriter& JsonWriter::string(std::string_view s) {
  separate();
  escaped(s);
  return *this;
}

void JsonWriter::escaped(std::string_view s) {
  out_ += '"';
  for (char c : s) {
    switch (c) {
      case '"': out_ += "\\\""; break;
      case '\\': out_ += "\\\\"; break;
      case '\n': out_ += "\\n"; break;
      case '\r': out_ += "\\r"; break;
      case '\t': out_ += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char hex[] = "0123456789abcdef";
          out_ += "\\u00";
          out_ += hex[(c >> 4) & 0xf];
          out_ += hex[c & 0xf];
        } else {
          out_ += c;  // UTF-8 passes through
        }
    }
  }
  out_ += '"';
}

JsonWriter& JsonWriter::raw(std::string_view json) {
  separate();
  out_ += json;
  return *this;
}

}  // namespace aspace::monitor

#pragma once
// JsonWriter: appends JSON to a string, commas and nesting kept for the caller, numbers written with
// std::to_chars at a fixed number of decimals (trailing zeros dropped). The board writes every
// overview row and session detail with it, many thousands a second at 500 sessions: a document
// type (nlohmann::json) built and dumped per row cost the monitor a quarter of its CPU.
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>

namespace aspace::monitor {

class JsonWriter {
 public:
  explicit JsonWriter(std::string& out) : out_(out) {}

  JsonWriter& beginObject() { return open('{'); }
  JsonWriter& endObject() { return close('}'); }
  JsonWriter& beginArray() { return open('['); }
  JsonWriter& endArray() { return close(']'); }
  /// The key of the next member (inside an object).
  JsonWriter& key(std::string_view name);
  /// A number rounded to `decimals` places; NaN and infinities are written as null.
  JsonWriter& number(double x, int decimals = 3);
  JsonWriter& integer(std::int64_t x);
  JsonWriter& unsignedInteger(std::uint64_t x);
  JsonWriter& boolean(bool x);
  JsonWriter& null();
  /// A string, escaped.
  JsonWriter& string(std::string_view s);
  /// Text that already is one JSON value.
  JsonWriter& raw(std::string_view json);

  template <class T>
  JsonWriter& member(std::string_view name, T x) {
    key(name);
    if constexpr (std::is_same_v<T, bool>) return boolean(x);
    else if constexpr (std::is_floating_point_v<T>) return number(x);
    else if constexpr (std::is_signed_v<T>) return integer(x);
    else return unsignedInteger(x);
  }

 private:
  JsonWriter& open(char c);
  JsonWriter& close(char c);
  void separate();  // the comma before a value, unless it follows a key or opens its container
  void escaped(std::string_view s);

  std::string& out_;
  bool first_[32] = {true};
  int depth_ = 0;
  bool after_key_ = false;
};

}  // namespace aspace::monitor

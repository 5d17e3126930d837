#include "aspace/acquisition/C3dParameters.h"

#include <algorithm>
#include <cctype>

#include "aspace/acquisition/ReadError.h"

namespace aspace::acquisition {

namespace {

std::string upper(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return out;
}

// C3D strings are fixed-width, padded with spaces or NULs.
std::string trimmed(std::string_view s) {
  const auto nul = s.find('\0');
  if (nul != std::string_view::npos) s = s.substr(0, nul);
  const auto first = s.find_first_not_of(' ');
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(' ');
  return std::string(s.substr(first, last - first + 1));
}

// Where a record's contents end, computed from its own fields; used to check its offset-to-next.
struct RecordExtent {
  bool ok = true;
  std::size_t data_end = 0;    // after the values: the least a correct offset can point to
  std::size_t record_end = 0;  // after the description
};

RecordExtent groupExtent(std::span<const std::uint8_t> section, std::size_t body) {
  RecordExtent e;
  const std::size_t size = section.size();
  e.record_end = body + 1 <= size ? std::min(size, body + 1 + section[body]) : size;
  e.data_end = body;
  return e;
}

// The values of a parameter of `type` (-1 characters, 1 byte, 2 int16, 4 float) with `count` elements.
void decodeValues(const std::uint8_t* data, int type, std::size_t count, C3dParameter& p, const C3dNumberDecoder& decoder) {
  if (type == -1) {
    const std::size_t width = p.dims.empty() ? 1 : static_cast<std::size_t>(p.dims[0]);
    const std::size_t columns = width == 0 ? 0 : count / width;
    p.strings.reserve(columns);
    for (std::size_t c = 0; c < columns; ++c)
      p.strings.push_back(trimmed(std::string_view(reinterpret_cast<const char*>(data + c * width), width)));
    return;
  }
  p.numbers.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (type == 1) p.numbers[i] = static_cast<std::int8_t>(data[i]);
    else if (type == 2) p.numbers[i] = decoder.int16(data + 2 * i);
    else p.numbers[i] = decoder.float32(data + 4 * i);
  }
}

// A parameter record from `body` (after its offset field): type, dimensions, values. Not ok when
// the type is unknown or its dimensions or values run past the section.
RecordExtent decodeParameter(std::span<const std::uint8_t> section, std::size_t body, const C3dNumberDecoder& decoder,
                             C3dParameter& p) {
  RecordExtent e;
  const std::size_t size = section.size();
  e.ok = false;
  if (body + 2 > size) return e;
  const int type = static_cast<std::int8_t>(section[body]);
  const std::size_t ndims = section[body + 1];
  std::size_t cursor = body + 2;
  if (type != -1 && type != 1 && type != 2 && type != 4) return e;
  if (cursor + ndims > size) return e;
  p.type = static_cast<C3dParameter::Type>(type);
  std::size_t count = 1;
  for (std::size_t d = 0; d < ndims; ++d) {
    p.dims.push_back(section[cursor + d]);
    count *= section[cursor + d];  // at most 255^7 in theory: checked against bytes below
    if (count > size) break;
  }
  cursor += ndims;
  const std::size_t elem = static_cast<std::size_t>(std::abs(type));
  if (count > size || cursor + count * elem > size) return e;
  decodeValues(&section[cursor], type, count, p, decoder);
  cursor += count * elem;
  e.ok = true;
  e.data_end = cursor;
  const std::size_t desc = cursor < size ? section[cursor] : 0;
  e.record_end = std::min(size, cursor + 1 + desc);
  return e;
}

}  // namespace

void C3dParameters::parse(std::span<const std::uint8_t> section, std::size_t declared_end,
                          const C3dNumberDecoder& decoder, const std::string& file,
                          std::vector<std::string>& warnings) {
  parameters_.clear();
  groups_.clear();
  const std::size_t size = section.size();
  if (size < 4) throw ReadError(file, "parameter section: expected at least 4 bytes, found " + std::to_string(size));
  std::vector<std::pair<int, std::size_t>> param_group_ids;  // group id per parameter, resolved at the end
  std::size_t pos = 4;
  bool beyond_warned = false;
  bool terminated = false;
  while (pos + 2 <= size) {
    const int name_len_signed = static_cast<std::int8_t>(section[pos]);
    const int id = static_cast<std::int8_t>(section[pos + 1]);
    if (name_len_signed == 0 || id == 0) {
      terminated = true;
      break;
    }
    const std::size_t name_len = static_cast<std::size_t>(std::abs(name_len_signed));
    const std::size_t offset_pos = pos + 2 + name_len;
    if (offset_pos + 2 > size) {
      warnings.push_back("parameter section: record at byte " + std::to_string(pos) + " runs past the end (" +
                         std::to_string(size) + " bytes); later parameters ignored");
      break;
    }
    if (!beyond_warned && pos >= declared_end) {
      warnings.push_back("parameter section: records continue beyond the " + std::to_string(declared_end) +
                         " bytes its header declares");
      beyond_warned = true;
    }
    const std::string name = trimmed(upper(std::string_view(reinterpret_cast<const char*>(&section[pos + 2]), name_len)));
    const std::size_t offset = decoder.uint16(&section[offset_pos]);
    const std::size_t body = offset_pos + 2;
    RecordExtent extent;
    if (id < 0) {
      extent = groupExtent(section, body);
      addGroup(-id, name);
    } else {
      C3dParameter p;
      p.name = name;
      extent = decodeParameter(section, body, decoder, p);
      if (extent.ok) {
        param_group_ids.emplace_back(id, parameters_.size());
        parameters_.push_back(std::move(p));
      } else {
        warnings.push_back("parameter section: parameter '" + name + "' at byte " + std::to_string(pos) +
                           " is malformed (type, dimensions or data run past the section); skipped");
      }
    }
    if (offset == 0) {
      terminated = true;
      break;
    }
    std::size_t next = offset_pos + offset;
    // A wrong "offset to next" that points into the record's own values would decode them as records:
    // then trust the record's fields. An offset that only skips the description is trusted (BTK's
    // badParameterOffset.c3d omits a description-length byte and its offsets are right).
    if (extent.ok && extent.data_end > 0 && next < extent.data_end) {
      warnings.push_back("parameter section: record '" + name + "' at byte " + std::to_string(pos) +
                         " has offset-to-next " + std::to_string(offset) + " pointing inside itself; using its end (byte " +
                         std::to_string(extent.record_end) + ")");
      next = extent.record_end;
    }
    if (next <= pos) break;  // cannot happen with offset > 0, kept as a loop guard
    pos = next;
  }
  if (!terminated && pos + 2 > size)
    warnings.push_back("parameter section: no terminating record before the end of the section");
  for (const auto& owner : param_group_ids) parameters_[owner.second].group = groupName(owner.first);
}

void C3dParameters::addGroup(int id, const std::string& name) {
  auto it = std::find_if(groups_.begin(), groups_.end(), [&](auto& g) { return g.first == id; });
  if (it == groups_.end()) groups_.emplace_back(id, name);
}

std::string C3dParameters::groupName(int id) const {
  auto it = std::find_if(groups_.begin(), groups_.end(), [id](auto& g) { return g.first == id; });
  return it != groups_.end() ? it->second : ("GROUP" + std::to_string(id));
}

const C3dParameter* C3dParameters::find(std::string_view group, std::string_view name) const {
  const std::string g = upper(group), n = upper(name);
  for (const auto& p : parameters_)
    if (p.group == g && p.name == n) return &p;
  return nullptr;
}

double C3dParameters::number(std::string_view group, std::string_view name, double fallback) const {
  const C3dParameter* p = find(group, name);
  if (!p || p->numbers.empty()) return fallback;
  return p->numbers[0];
}

std::vector<std::string> C3dParameters::strings(std::string_view group, std::string_view name) const {
  const C3dParameter* p = find(group, name);
  return p ? p->strings : std::vector<std::string>{};
}

bool C3dParameters::hasGroup(std::string_view group) const {
  const std::string g = upper(group);
  return std::any_of(groups_.begin(), groups_.end(), [&](auto& x) { return x.second == g; });
}

}  // namespace aspace::acquisition

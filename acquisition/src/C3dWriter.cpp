#include "aspace/acquisition/C3dWriter.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "aspace/acquisition/C3dHeader.h"

namespace aspace::acquisition {

namespace {

constexpr int kMaxWord = 65535;  // the largest unsigned 16-bit word: counts, frames and block numbers

constexpr std::size_t kBlock = 512;
constexpr float kScale = -0.001f;  // negative: float storage; |scale| = metres per residual unit

void putU16(std::vector<std::uint8_t>& b, std::size_t at, std::uint16_t v) {
  b[at] = static_cast<std::uint8_t>(v & 0xFF);
  b[at + 1] = static_cast<std::uint8_t>(v >> 8);
}
void putF32(std::vector<std::uint8_t>& b, std::size_t at, float v) { std::memcpy(&b[at], &v, 4); }

// Builds the parameter section records (after the 4-byte section header).
class ParameterSection {
 public:
  void group(int id, const std::string& name, const std::string& description) {
    begin(name, static_cast<std::int8_t>(-id));
    const std::size_t offset_at = bytes_.size();
    push16(0);
    bytes_.push_back(static_cast<std::uint8_t>(description.size()));
    bytes_.insert(bytes_.end(), description.begin(), description.end());
    patchOffset(offset_at);
  }
  void int16s(int group, const std::string& name, const std::vector<int>& dims, const std::vector<std::int16_t>& v) {
    std::vector<std::uint8_t> data;
    for (auto x : v) {
      data.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(x) & 0xFF));
      data.push_back(static_cast<std::uint8_t>(static_cast<std::uint16_t>(x) >> 8));
    }
    parameter(group, name, 2, dims, data);
  }
  void int16(int group, const std::string& name, std::int16_t v) { int16s(group, name, {}, {v}); }
  void floats(int group, const std::string& name, const std::vector<int>& dims, const std::vector<float>& v) {
    std::vector<std::uint8_t> data(v.size() * 4);
    if (!v.empty()) std::memcpy(data.data(), v.data(), data.size());
    parameter(group, name, 4, dims, data);
  }
  void real(int group, const std::string& name, float v) { floats(group, name, {}, {v}); }
  void bytes8(int group, const std::string& name, const std::vector<int>& dims, const std::vector<std::uint8_t>& v) {
    parameter(group, name, 1, dims, v);
  }
  /// A character array of fixed-width, space-padded strings: dims (width, count), or (width) for one.
  void strings(int group, const std::string& name, const std::vector<std::string>& values, bool single = false) {
    std::size_t width = 1;
    for (const auto& s : values) width = std::max(width, s.size());
    if (width > 255) throw std::invalid_argument("C3D parameter " + name + ": string longer than 255 characters");
    std::vector<std::uint8_t> data;
    for (const auto& s : values) {
      data.insert(data.end(), s.begin(), s.end());
      data.insert(data.end(), width - s.size(), ' ');
    }
    if (single) parameter(group, name, -1, {static_cast<int>(width)}, data);
    else parameter(group, name, -1, {static_cast<int>(width), static_cast<int>(values.size())}, data);
  }
  const std::vector<std::uint8_t>& bytes() const { return bytes_; }

 private:
  void begin(const std::string& name, std::int8_t id) {
    if (name.empty() || name.size() > 127) throw std::invalid_argument("C3D name '" + name + "' must be 1-127 characters");
    bytes_.push_back(static_cast<std::uint8_t>(name.size()));
    bytes_.push_back(static_cast<std::uint8_t>(id));
    bytes_.insert(bytes_.end(), name.begin(), name.end());
  }
  void push16(std::uint16_t v) {
    bytes_.push_back(static_cast<std::uint8_t>(v & 0xFF));
    bytes_.push_back(static_cast<std::uint8_t>(v >> 8));
  }
  void patchOffset(std::size_t offset_at) {
    const std::size_t offset = bytes_.size() - offset_at;  // from the offset field to the next record
    if (offset > kMaxWord) throw std::invalid_argument("C3D parameter record larger than 65535 bytes");
    bytes_[offset_at] = static_cast<std::uint8_t>(offset & 0xFF);
    bytes_[offset_at + 1] = static_cast<std::uint8_t>(offset >> 8);
  }
  void parameter(int group, const std::string& name, std::int8_t type, const std::vector<int>& dims,
                 const std::vector<std::uint8_t>& data) {
    for (int d : dims)
      if (d < 0 || d > 255) throw std::invalid_argument("C3D parameter " + name + ": dimension " + std::to_string(d) + " outside 0..255");
    begin(name, static_cast<std::int8_t>(group));
    const std::size_t offset_at = bytes_.size();
    push16(0);
    bytes_.push_back(static_cast<std::uint8_t>(type));
    bytes_.push_back(static_cast<std::uint8_t>(dims.size()));
    for (int d : dims) bytes_.push_back(static_cast<std::uint8_t>(d));
    bytes_.insert(bytes_.end(), data.begin(), data.end());
    bytes_.push_back(0);  // no description
    patchOffset(offset_at);
  }
  std::vector<std::uint8_t> bytes_;
};

enum Group { kPoint = 1, kAnalog = 2, kEvent = 3, kEventContext = 4, kSubjects = 5, kManufacturer = 6, kTrial = 7 };

// Event contexts in the order of EVENT_CONTEXT (icon id = index), as gait tools write them.
struct Context {
  const char* label;
  const char* description;
  std::int16_t colour[3];
};
constexpr Context kContexts[] = {{"General", "For other events", {255, 164, 0}},
                                 {"Left", "Left side", {255, 0, 0}},
                                 {"Right", "Right side", {0, 255, 0}}};

std::int16_t eventIcon(const std::string& label) {
  if (label == "Foot Strike") return 1;
  if (label == "Foot Off") return 2;
  return 0;
}

/// A count of up to 65535 stored in a signed 16-bit parameter (the manual's convention).
std::int16_t count16(std::size_t n) { return static_cast<std::int16_t>(static_cast<std::uint16_t>(n)); }

/// Strings in chunks of 255 (a dimension is one byte): NAME, NAME2, NAME3...
void chunkedStrings(ParameterSection& ps, int group, const std::string& name, const std::vector<std::string>& values) {
  const std::size_t n = values.size();
  for (std::size_t start = 0, k = 1; start < n || (n == 0 && k == 1); start += 255, ++k) {
    std::vector<std::string> chunk(values.begin() + static_cast<std::ptrdiff_t>(start),
                                   values.begin() + static_cast<std::ptrdiff_t>(std::min(n, start + 255)));
    ps.strings(group, k == 1 ? name : name + std::to_string(k), chunk);
    if (n == 0) break;
  }
}

}  // namespace

std::optional<std::pair<std::string, std::string>> C3dWriter::screenAxes(char up_axis) {
  switch (up_axis) {
    case 'x': return std::pair<std::string, std::string>{"+Y", "+X"};
    case 'y': return std::pair<std::string, std::string>{"+X", "+Y"};
    case 'z': return std::pair<std::string, std::string>{"+X", "+Z"};
    default: return std::nullopt;
  }
}

namespace {

void checkWritable(const Recording& rec) {
  const analysis::MarkerSequence& m = rec.markers;
  const int points = m.markerCount();
  const int frames = m.frameCount();
  if (!(m.rate_hz > 0) || !std::isfinite(m.rate_hz)) throw std::invalid_argument(rec.file + ": C3D needs a positive rate");
  if (m.positions.cols() != 3 * points || m.missing.cols() != points || m.missing.rows() != frames)
    throw std::invalid_argument(rec.file + ": marker arrays do not match " + std::to_string(points) + " labels");
  if (points > kMaxWord) throw std::invalid_argument(rec.file + ": more than 65535 points");
  if (rec.first_frame < 1 || rec.first_frame > kMaxWord)
    throw std::invalid_argument(rec.file + ": first frame " + std::to_string(rec.first_frame) + " outside 1..65535");
  if (rec.events.size() > C3dWriter::kMaxEvents)
    throw std::invalid_argument(rec.file + ": " + std::to_string(rec.events.size()) + " events, C3D's EVENT group holds " +
                                std::to_string(C3dWriter::kMaxEvents));
}

std::int64_t lastFrame(const Recording& rec) {
  return static_cast<std::int64_t>(rec.first_frame) + rec.markers.frameCount() - 1;
}

void pointParameters(ParameterSection& ps, const Recording& rec) {
  const analysis::MarkerSequence& m = rec.markers;
  const int frames = m.frameCount();
  ps.group(kPoint, "POINT", "3-D point parameters");
  ps.int16(kPoint, "USED", count16(static_cast<std::size_t>(m.markerCount())));
  if (frames <= kMaxWord) ps.int16(kPoint, "FRAMES", count16(static_cast<std::size_t>(frames)));
  else ps.real(kPoint, "LONG_FRAMES", static_cast<float>(frames));  // beyond 16 bits (Vicon's convention)
  ps.int16(kPoint, "DATA_START", 0);  // patched once the section size is known (patchDataStart)
  ps.real(kPoint, "SCALE", kScale);
  ps.real(kPoint, "RATE", static_cast<float>(m.rate_hz));
  ps.strings(kPoint, "UNITS", {"m"}, true);
  chunkedStrings(ps, kPoint, "LABELS", m.labels);
  std::vector<std::string> descriptions;
  descriptions.reserve(m.labels.size());
  for (const auto& l : m.labels) descriptions.push_back(l.substr(0, 255));
  chunkedStrings(ps, kPoint, "DESCRIPTIONS", descriptions);
  if (const auto screen = C3dWriter::screenAxes(rec.declared_up_axis)) {
    ps.strings(kPoint, "X_SCREEN", {screen->first}, true);
    ps.strings(kPoint, "Y_SCREEN", {screen->second}, true);
  }
}

void eventParameters(ParameterSection& ps, const Recording& rec) {
  const int nevents = static_cast<int>(rec.events.size());
  ps.group(kEvent, "EVENT", "events");
  ps.int16(kEvent, "USED", count16(static_cast<std::size_t>(nevents)));
  if (nevents == 0) return;
  std::vector<std::string> labels, contexts, event_descriptions, subjects;
  std::vector<float> times;
  std::vector<std::int16_t> icons;
  for (const auto& e : rec.events) {
    labels.push_back(e.label.empty() ? "Event" : e.label);
    contexts.push_back(e.context.empty() ? "General" : e.context);
    event_descriptions.push_back((e.description.empty() ? labels.back() : e.description).substr(0, 255));
    subjects.push_back(rec.subject.empty() ? " " : rec.subject);
    const double minutes = std::floor(e.time_s / 60.0);
    times.push_back(static_cast<float>(minutes));
    times.push_back(static_cast<float>(e.time_s - minutes * 60.0));
    icons.push_back(eventIcon(labels.back()));
  }
  ps.strings(kEvent, "CONTEXTS", contexts);
  ps.strings(kEvent, "LABELS", labels);
  ps.strings(kEvent, "DESCRIPTIONS", event_descriptions);
  ps.strings(kEvent, "SUBJECTS", subjects);
  ps.floats(kEvent, "TIMES", {2, nevents}, times);
  ps.int16s(kEvent, "ICON_IDS", {nevents}, icons);
  ps.bytes8(kEvent, "GENERIC_FLAGS", {nevents}, std::vector<std::uint8_t>(static_cast<std::size_t>(nevents), 0));
}

void eventContextParameters(ParameterSection& ps) {
  ps.group(kEventContext, "EVENT_CONTEXT", "event contexts");
  ps.int16(kEventContext, "USED", static_cast<std::int16_t>(std::size(kContexts)));
  std::vector<std::string> labels, context_descriptions;
  std::vector<std::int16_t> icons, colours;
  for (std::size_t i = 0; i < std::size(kContexts); ++i) {
    labels.emplace_back(kContexts[i].label);
    context_descriptions.emplace_back(kContexts[i].description);
    icons.push_back(static_cast<std::int16_t>(i));
    colours.insert(colours.end(), std::begin(kContexts[i].colour), std::end(kContexts[i].colour));
  }
  const int n = static_cast<int>(std::size(kContexts));
  ps.int16s(kEventContext, "ICON_IDS", {n}, icons);
  ps.strings(kEventContext, "LABELS", labels);
  ps.strings(kEventContext, "DESCRIPTIONS", context_descriptions);
  ps.int16s(kEventContext, "COLOURS", {3, n}, colours);
}

// Every group the writer emits, in file order.
std::vector<std::uint8_t> parameterRecords(const Recording& rec) {
  ParameterSection ps;
  pointParameters(ps, rec);
  // No analog channels: header word 10 (samples per frame) is 0, so ANALOG:RATE is 0 too
  // (ANALOG:RATE = word 10 x POINT:RATE, the rule readers check).
  ps.group(kAnalog, "ANALOG", "analog data parameters");
  ps.int16(kAnalog, "USED", 0);
  ps.real(kAnalog, "RATE", 0.0f);
  eventParameters(ps, rec);
  eventContextParameters(ps);
  ps.group(kSubjects, "SUBJECTS", "subjects");
  ps.int16(kSubjects, "USED", rec.subject.empty() ? 0 : 1);
  if (!rec.subject.empty()) ps.strings(kSubjects, "NAMES", {rec.subject});
  ps.group(kManufacturer, "MANUFACTURER", "writer");
  ps.strings(kManufacturer, "COMPANY", {"aspace"}, true);
  ps.strings(kManufacturer, "SOFTWARE", {"aspace export"}, true);
  // The frame range as two 16-bit words each (low, high): holds frame numbers beyond 65535.
  ps.group(kTrial, "TRIAL", "trial");
  auto field = [](std::int64_t v) {
    const auto u = static_cast<std::uint32_t>(v);
    return std::vector<std::int16_t>{static_cast<std::int16_t>(u & 0xFFFF), static_cast<std::int16_t>(u >> 16)};
  };
  ps.int16s(kTrial, "ACTUAL_START_FIELD", {2}, field(rec.first_frame));
  ps.int16s(kTrial, "ACTUAL_END_FIELD", {2}, field(lastFrame(rec)));
  return ps.bytes();
}

// POINT:DATA_START: finds its record (name "DATA_START", group 1) and overwrites the value.
void patchDataStart(std::vector<std::uint8_t>& params, std::size_t data_block) {
  for (std::size_t pos = 0; pos + 12 < params.size();) {
    const std::size_t len = params[pos];
    const std::size_t offset = params[pos + 2 + len] | (params[pos + 3 + len] << 8);
    if (len == 10 && params[pos + 1] == kPoint && std::memcmp(&params[pos + 2], "DATA_START", 10) == 0) {
      const std::size_t value_at = pos + 2 + len + 2 + 2;  // offset, type, ndims (0 dims)
      params[value_at] = static_cast<std::uint8_t>(data_block & 0xFF);
      params[value_at + 1] = static_cast<std::uint8_t>(data_block >> 8);
      return;
    }
    pos += 2 + len + offset;
  }
}

// Header block (words are 16-bit, 1-based in the manual; byte offset = 2 x (word - 1)).
void writeHeader(std::vector<std::uint8_t>& out, const Recording& rec, std::size_t data_block) {
  out[0] = 2;                                   // word 1: parameter section at block 2
  out[1] = 0x50;                                //         C3D key
  putU16(out, 2, static_cast<std::uint16_t>(rec.markers.markerCount()));  // word 2: POINT:USED
  putU16(out, 4, 0);                            // word 3: analog samples per frame, all channels
  putU16(out, 6, static_cast<std::uint16_t>(rec.first_frame));  // word 4
  putU16(out, 8, static_cast<std::uint16_t>(std::min<std::int64_t>(lastFrame(rec), kMaxWord)));  // word 5
  putU16(out, 10, 0);                           // word 6: maximum interpolation gap (none made)
  putF32(out, 12, kScale);                      // words 7-8: POINT:SCALE
  putU16(out, 16, static_cast<std::uint16_t>(data_block));  // word 9: POINT:DATA_START
  putU16(out, 18, 0);                           // word 10: analog samples per channel per frame
  putF32(out, 20, static_cast<float>(rec.markers.rate_hz));  // words 11-12: POINT:RATE
  const int header_events = std::min(static_cast<int>(rec.events.size()), 18);
  if (header_events == 0) return;
  putU16(out, 298, C3dHeader::event_key);  // word 150: header events present
  putU16(out, 300, static_cast<std::uint16_t>(header_events));
  for (int i = 0; i < header_events; ++i) {
    const auto& e = rec.events[static_cast<std::size_t>(i)];
    putF32(out, 304 + 4 * i, static_cast<float>(e.time_s));
    out[376 + i] = 1;  // display flag: on
    std::string label = e.label.substr(0, 4);
    label.resize(4, ' ');
    std::memcpy(&out[396 + 4 * i], label.data(), 4);
  }
}

// Point data: x, y, z, word 4 per point; word 4 = -1 for a missing sample, else residual (mm).
void writePoints(std::uint8_t* d, const analysis::MarkerSequence& m) {
  const int points = m.markerCount();
  const int frames = m.frameCount();
  const bool has_residual = m.residual.rows() == frames && m.residual.cols() == points;
  for (int f = 0; f < frames; ++f) {
    for (int p = 0; p < points; ++p) {
      float v[4];
      if (m.isMissing(f, p)) {
        v[0] = v[1] = v[2] = 0.0f;
        v[3] = -1.0f;
      } else {
        v[0] = static_cast<float>(m.positions(f, 3 * p));
        v[1] = static_cast<float>(m.positions(f, 3 * p + 1));
        v[2] = static_cast<float>(m.positions(f, 3 * p + 2));
        const float r = has_residual ? m.residual(f, p) : 0.0f;
        v[3] = r > 0 ? static_cast<float>(std::min(255L, std::lround(r / -kScale))) : 0.0f;
      }
      std::memcpy(d, v, 16);
      d += 16;
    }
  }
}

}  // namespace

std::vector<std::uint8_t> C3dWriter::encode(const Recording& rec) {
  checkWritable(rec);
  std::vector<std::uint8_t> params = parameterRecords(rec);
  const std::size_t param_bytes = 4 + params.size() + 2;  // + a zero terminator record
  const std::size_t param_blocks = (param_bytes + kBlock - 1) / kBlock;
  if (param_blocks > 255) throw std::invalid_argument(rec.file + ": parameter section exceeds 255 blocks");
  const std::size_t data_block = 2 + param_blocks;  // 1-based
  if (data_block > kMaxWord) throw std::invalid_argument(rec.file + ": data start beyond block 65535");
  patchDataStart(params, data_block);

  const analysis::MarkerSequence& m = rec.markers;
  const std::size_t frame_bytes = static_cast<std::size_t>(m.markerCount()) * 16;
  const std::size_t data_bytes = frame_bytes * static_cast<std::size_t>(m.frameCount());
  const std::size_t data_blocks = (data_bytes + kBlock - 1) / kBlock;
  std::vector<std::uint8_t> out((data_block - 1 + data_blocks) * kBlock, 0);
  writeHeader(out, rec, data_block);
  // Parameter section.
  const std::size_t p0 = kBlock;
  out[p0] = 1;
  out[p0 + 1] = 0x50;
  out[p0 + 2] = static_cast<std::uint8_t>(param_blocks);
  out[p0 + 3] = 84;  // Intel
  std::memcpy(&out[p0 + 4], params.data(), params.size());
  writePoints(out.data() + (data_block - 1) * kBlock, m);
  return out;
}

void C3dWriter::write(const Recording& recording, const std::string& path) {
  const auto bytes = encode(recording);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path + ": cannot create C3D file");
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace aspace::acquisition

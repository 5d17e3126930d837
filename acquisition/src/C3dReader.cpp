#include "aspace/acquisition/C3dReader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>

#include "aspace/acquisition/C3dHeader.h"
#include "aspace/acquisition/C3dNumberDecoder.h"
#include "aspace/acquisition/C3dParameters.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingText.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {

namespace {

constexpr double nan_value = std::numeric_limits<double>::quiet_NaN();

std::string hexByte(unsigned v) {
  char buf[8];
  std::snprintf(buf, sizeof buf, "0x%02X", v & 0xFFu);
  return buf;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Metres per stored unit; 0 when the unit is not recognised.
double metresPerUnit(const std::string& units) {
  const std::string u = lower(units);
  if (u == "mm" || u == "millimeters" || u == "millimetres") return 0.001;
  if (u == "cm" || u == "centimeters" || u == "centimetres") return 0.01;
  if (u == "m" || u == "meters" || u == "metres") return 1.0;
  if (u == "in" || u == "inch" || u == "inches") return 0.0254;
  if (u == "ft" || u == "feet") return 0.3048;
  return 0.0;
}

struct PointLayout {
  const std::uint8_t* data = nullptr;
  std::size_t frame_bytes = 0;
  int frames = 0;
  int points = 0;
  double coordinate_scale = 1.0;  // stored value -> metres (int: |SCALE| * unit; float: unit)
  double residual_scale = 1.0;    // residual byte -> metres (|SCALE| * unit)
};

// Decodes the whole point section in one pass over the buffer, specialised per processor and storage.
// Word 4: a negative value means invalid; otherwise bits 8-14 are the camera mask and the low byte
// the residual in units of |SCALE|. In float files word 4 is a float holding that integer.
// A sample stored as exactly (0,0,0) with word 4 == 0 (no camera, no residual) is also missing:
// sample23 (Vicon) writes its gaps that way, and a real marker cannot sit exactly on the origin
// unseen by every camera.
template <C3dProcessor P, bool Float>
std::int64_t decodePoints(const PointLayout& in, analysis::MarkerSequence& out) {
  using D = C3dDecode<P>;
  std::int64_t zero_gaps = 0;
  double* pos = out.positions.data();
  std::uint8_t* missing = out.missing.data();
  float* residual = out.residual.data();
  const int points = in.points;
  for (int f = 0; f < in.frames; ++f) {
    const std::uint8_t* p = in.data + static_cast<std::size_t>(f) * in.frame_bytes;
    for (int m = 0; m < points; ++m) {
      double x, y, z;
      std::int32_t word4;
      bool valid;
      if constexpr (Float) {
        const float fx = D::float32(p), fy = D::float32(p + 4), fz = D::float32(p + 8), fw = D::float32(p + 12);
        p += 16;
        x = fx;
        y = fy;
        z = fz;
        // Float -> integer first, then split into bytes (c3d.org programmer's notes). Writers store
        // the 16-bit word: Vicon writes invalid as 65535.0 (0xFFFF, i.e. -1 as int16), others -1.0.
        // Values outside 16 bits (e.g. Motion Analysis' 9999999-style occlusion codes) cannot be a
        // camera mask + residual word and are read as invalid.
        valid = std::isfinite(fw) && fw > -32768.5f && fw < 65535.5f && std::isfinite(fx) && std::isfinite(fy) &&
                std::isfinite(fz);
        // Rounded half away from zero as std::lround does, inline (lroundf is a libm call per sample):
        // in double, fw ± 0.5 is exact, so truncating it rounds every float of the range as lround.
        const double w = static_cast<double>(fw);
        const long rounded = valid ? static_cast<long>(w < 0 ? w - 0.5 : w + 0.5) : 0;
        word4 = valid ? static_cast<std::int16_t>(static_cast<std::uint16_t>(rounded & 0xFFFF)) : -1;
        valid = word4 >= 0;
      } else {
        x = D::int16(p);
        y = D::int16(p + 2);
        z = D::int16(p + 4);
        word4 = D::int16(p + 6);
        p += 8;
        valid = word4 >= 0;
      }
      if (valid && word4 == 0 && x == 0.0 && y == 0.0 && z == 0.0) {
        valid = false;
        ++zero_gaps;
      }
      if (valid) {
        pos[0] = x * in.coordinate_scale;
        pos[1] = y * in.coordinate_scale;
        pos[2] = z * in.coordinate_scale;
        *missing = 0;
        *residual = static_cast<float>((word4 & 0xFF) * in.residual_scale);
      } else {
        pos[0] = pos[1] = pos[2] = nan_value;
        *missing = 1;
        *residual = -1.0f;
      }
      pos += 3;
      ++missing;
      ++residual;
    }
  }
  return zero_gaps;
}

template <C3dProcessor P>
std::int64_t decodePointsFor(bool float_storage, const PointLayout& in, analysis::MarkerSequence& out) {
  return float_storage ? decodePoints<P, true>(in, out) : decodePoints<P, false>(in, out);
}

// Labels from POINT:LABELS, LABELS2, LABELS3... (more than 255 points spill into the later ones).
std::vector<std::string> pointLabels(const C3dParameters& params) {
  std::vector<std::string> labels = params.strings("POINT", "LABELS");
  for (int k = 2;; ++k) {
    const C3dParameter* more = params.find("POINT", "LABELS" + std::to_string(k));
    if (!more) break;
    labels.insert(labels.end(), more->strings.begin(), more->strings.end());
  }
  return labels;
}

// Frame count parameters written when the 16-bit header words overflow.
double frameCountParameter(const C3dParameters& params, const C3dParameter* p) {
  if (!p || p->numbers.empty()) return -1;
  return p->type == C3dParameter::integer ? p->unsignedNumber(0) : p->numbers[0];
}

std::int64_t twoWordField(const C3dParameter* p) {
  if (!p || p->numbers.size() < 2 || p->type != C3dParameter::integer) return -1;
  return static_cast<std::int64_t>(p->unsignedNumber(0)) + 65536 * static_cast<std::int64_t>(p->unsignedNumber(1));
}

// Model outputs named by POINT:TYPE_GROUPS (pairs: list parameter, unit type, e.g. ANGLES/ANGLE) or,
// without it, the groups the C3D format names. Their values are in POINT:<TYPE>_UNITS, not in
// POINT:UNITS: the decoder applied the marker scaling, so the value in the quantity's own unit is the
// decoded coordinate divided by it. Groups whose unit is a length are positions (modelled markers) and
// stay markers only.
PointQuantities pointQuantities(const C3dParameters& params, const std::vector<std::string>& stored_labels,
                                const analysis::MarkerSequence& seq, double unit_m) {
  std::vector<std::string> groups = params.strings("POINT", "TYPE_GROUPS");
  if (groups.size() < 2) groups = {"ANGLES", "ANGLE", "FORCES", "FORCE", "MOMENTS", "MOMENT", "POWERS", "POWER"};
  PointQuantities q;
  std::vector<int> points;
  for (std::size_t g = 0; g + 1 < groups.size(); g += 2) {
    const std::string kind = lower(groups[g + 1]);
    if (kind.empty()) continue;
    const std::vector<std::string> units = params.strings("POINT", groups[g + 1] + "_UNITS");
    const std::string unit = units.empty() ? std::string() : units[0];
    if (metresPerUnit(unit) != 0) continue;
    for (const std::string& label : params.strings("POINT", groups[g])) {
      const auto at = std::find(stored_labels.begin(), stored_labels.end(), label);
      if (label.empty() || at == stored_labels.end()) continue;
      const int point = static_cast<int>(at - stored_labels.begin());
      if (std::find(points.begin(), points.end(), point) != points.end()) continue;
      points.push_back(point);
      q.labels.push_back(seq.labels[static_cast<std::size_t>(point)]);
      q.kinds.push_back(kind);
      q.units.push_back(unit);
    }
  }
  q.values.resize(seq.frameCount(), 3 * static_cast<Eigen::Index>(points.size()));
  for (std::size_t k = 0; k < points.size(); ++k)
    q.values.middleCols(3 * static_cast<Eigen::Index>(k), 3) = seq.positions.middleCols(3 * points[k], 3) / unit_m;
  return q;
}

constexpr std::size_t block = C3dHeader::block_size;
// The header's 16-bit last-frame word when the real count does not fit (ezc3d #372).
constexpr int header_frame_limit = 65535;

// Where the parameter section starts and which processor wrote the file: what must be known
// before the header's numbers can be decoded.
struct FileStart {
  std::size_t param_block = 0;
  std::size_t param_offset = 0;
  C3dProcessor processor = C3dProcessor::intel;
};

FileStart checkStart(std::span<const std::uint8_t> bytes, const std::string& name) {
  const std::size_t size = bytes.size();
  if (size == 0) throw ReadError(name, "file is empty (expected a 512-byte C3D header)");
  if (size < block)
    throw ReadError(name, "expected a 512-byte C3D header, found only " + std::to_string(size) + " bytes");
  if (bytes[1] != 0x50)
    throw ReadError(name, "not a C3D file: expected key 0x50 in byte 2, found " + hexByte(bytes[1]));
  FileStart start;
  start.param_block = bytes[0];
  if (start.param_block == 0) throw ReadError(name, "header points to parameter block 0 (blocks start at 1)");
  start.param_offset = (start.param_block - 1) * block;
  if (start.param_offset + 4 > size)
    throw ReadError(name, "parameter section at block " + std::to_string(start.param_block) + " lies beyond the end of the file (" +
                              std::to_string(size) + " bytes)");
  const unsigned proc_byte = bytes[start.param_offset + 3];
  if (proc_byte < 84 || proc_byte > 86)
    throw ReadError(name, "unknown processor type: expected byte 84 (Intel), 85 (DEC) or 86 (MIPS) at parameter byte 4, found " +
                              std::to_string(proc_byte));
  start.processor = static_cast<C3dProcessor>(proc_byte);
  return start;
}

// Parameters: bounded by the data section when it follows them, else by the file.
C3dParameters readParameters(std::span<const std::uint8_t> bytes, const FileStart& start, const C3dHeader& header,
                             const C3dNumberDecoder& decoder, const std::string& name, std::vector<std::string>& warnings) {
  const std::size_t size = bytes.size();
  std::size_t param_end = size;
  if (header.data_start_block > static_cast<int>(start.param_block))
    param_end = std::min(size, static_cast<std::size_t>(header.data_start_block - 1) * block);
  const std::size_t declared_param_bytes = static_cast<std::size_t>(bytes[start.param_offset + 2]) * block;
  C3dParameters params;
  params.parse(bytes.subspan(start.param_offset, param_end - start.param_offset), declared_param_bytes, decoder, name, warnings);
  return params;
}

// How the point section is laid out: points, analog words, storage, scale and rate.
struct PointFormat {
  int points = 0;
  int analog_per_frame = 0;
  double scale = 0;
  bool float_storage = false;
  double rate = 0;

  std::size_t frameBytes(bool is_float) const {
    return (static_cast<std::size_t>(points) * 4 + static_cast<std::size_t>(analog_per_frame)) * (is_float ? 4 : 2);
  }
};

PointFormat pointFormat(const C3dHeader& header, const C3dParameters& params, const std::string& name,
                        std::vector<std::string>& warnings) {
  PointFormat f;
  f.points = header.point_count;
  const double used = params.number("POINT", "USED", -1);
  if (used >= 0 && static_cast<int>(params.find("POINT", "USED")->unsignedNumber(0)) != f.points)
    warnings.push_back("POINT:USED is " + std::to_string(static_cast<int>(used)) + " but the header says " +
                       std::to_string(f.points) + " points; using the header (it defines the frame layout)");
  f.scale = params.number("POINT", "SCALE", nan_value);
  if (!std::isfinite(f.scale)) {
    f.scale = header.scale;
    if (!params.find("POINT", "SCALE")) warnings.push_back("POINT:SCALE missing; using the header scale");
  }
  if (!std::isfinite(f.scale)) throw ReadError(name, "point scale is not a finite number");
  f.float_storage = f.scale < 0;
  f.rate = params.number("POINT", "RATE", nan_value);
  if (!std::isfinite(f.rate) || f.rate <= 0) {
    if (!params.find("POINT", "RATE")) warnings.push_back("POINT:RATE missing; using the header rate");
    f.rate = header.rate_hz;
  }
  f.analog_per_frame = header.analog_per_frame;
  return f;
}

// The declared frames: the header's, unless TRIAL:ACTUAL_*_FIELD, POINT:LONG_FRAMES or POINT:FRAMES
// (written when the 16-bit header words overflow) say otherwise.
struct FrameRange {
  std::int64_t first = 0;
  std::int64_t count = 0;
};

FrameRange frameRange(const C3dHeader& header, const C3dParameters& params, const std::string& name,
                      std::vector<std::string>& warnings) {
  FrameRange r{header.first_frame, static_cast<std::int64_t>(header.last_frame) - header.first_frame + 1};
  const std::int64_t actual_start = twoWordField(params.find("TRIAL", "ACTUAL_START_FIELD"));
  const std::int64_t actual_end = twoWordField(params.find("TRIAL", "ACTUAL_END_FIELD"));
  const double long_frames = frameCountParameter(params, params.find("POINT", "LONG_FRAMES"));
  const double point_frames = frameCountParameter(params, params.find("POINT", "FRAMES"));
  if (actual_start >= 1 && actual_end >= actual_start) {
    if (actual_start != r.first || actual_end - actual_start + 1 != r.count) {
      if (header.last_frame != header_frame_limit && r.count > 0)
        warnings.push_back("TRIAL:ACTUAL_START_FIELD/ACTUAL_END_FIELD (" + std::to_string(actual_start) + "-" +
                           std::to_string(actual_end) + ") differ from the header frames; using TRIAL");
      r.first = actual_start;
      r.count = actual_end - actual_start + 1;
    }
  } else if (long_frames > 0 && std::llround(long_frames) != r.count) {
    r.count = std::llround(long_frames);
  } else if (point_frames > 0 && std::llround(point_frames) != r.count) {
    if (r.count > 0 && header.last_frame != header_frame_limit)
      warnings.push_back("POINT:FRAMES is " + std::to_string(std::llround(point_frames)) + " but the header spans " +
                         std::to_string(r.count) + " frames; using POINT:FRAMES");
    r.count = std::llround(point_frames);
  }
  if (r.count < 0) {
    warnings.push_back("header last frame " + std::to_string(header.last_frame) + " precedes first frame " +
                       std::to_string(header.first_frame) + "; no frames read");
    r.count = 0;
  }
  if (r.first > std::numeric_limits<int>::max()) throw ReadError(name, "first frame " + std::to_string(r.first) + " out of range");
  return r;
}

// Where the point data starts and how many complete frames the file holds.
struct DataSection {
  std::size_t data_block = 0;
  std::size_t frame_bytes = 0;
  std::int64_t frames = 0;
};

std::size_t dataStartBlock(const C3dHeader& header, const C3dParameters& params, std::vector<std::string>& warnings) {
  std::size_t data_block = static_cast<std::size_t>(header.data_start_block);
  const C3dParameter* data_start = params.find("POINT", "DATA_START");
  if (data_block == 0 && data_start && !data_start->numbers.empty())
    data_block = static_cast<std::size_t>(data_start->unsignedNumber(0));
  else if (data_start && !data_start->numbers.empty() && data_start->unsignedNumber(0) != data_block)
    warnings.push_back("POINT:DATA_START is " + std::to_string(static_cast<long>(data_start->unsignedNumber(0))) +
                       " but the header says block " + std::to_string(data_block) + "; using the header");
  return data_block;
}

// May correct the storage (a SCALE sign naming the wrong one) and the count (a header at its 16-bit limit).
DataSection dataSection(std::size_t size, const C3dHeader& header, const C3dParameters& params, PointFormat& format,
                        FrameRange& range, const std::string& name, std::vector<std::string>& warnings) {
  DataSection d;
  d.data_block = dataStartBlock(header, params, warnings);
  d.frame_bytes = format.frameBytes(format.float_storage);
  std::int64_t& count = range.count;
  if (count <= 0 || d.frame_bytes == 0) return d;
  if (d.data_block == 0) throw ReadError(name, "data start block is 0 (blocks start at 1)");
  const std::size_t data_offset = (d.data_block - 1) * block;
  if (data_offset >= size)
    throw ReadError(name, "data section at block " + std::to_string(d.data_block) + " lies beyond the end of the file (" +
                              std::to_string(size) + " bytes)");
  const std::size_t available_bytes = size - data_offset;
  // A file whose SCALE sign names the wrong storage: the data size tells which one was written.
  const std::size_t other_bytes = static_cast<std::size_t>(count) * format.frameBytes(!format.float_storage);
  if (static_cast<std::size_t>(count) * d.frame_bytes > available_bytes && other_bytes <= available_bytes &&
      other_bytes + block > available_bytes) {
    warnings.push_back(std::string("POINT:SCALE sign says ") + (format.float_storage ? "float" : "int16") +
                       " storage but the data section holds exactly the declared frames as " +
                       (format.float_storage ? "int16" : "float") + "; reading it as such");
    format.float_storage = !format.float_storage;
    d.frame_bytes = format.frameBytes(format.float_storage);
  }
  const auto complete_frames = static_cast<std::int64_t>(available_bytes / d.frame_bytes);
  // Writers that overflow the 16-bit header leave 65535 there (ezc3d #372); with no parameter
  // giving the real count, the complete frames in the file are the count.
  if (header.last_frame == header_frame_limit && count == header_frame_limit && complete_frames > count) {
    warnings.push_back("header last frame is 65535 (16-bit limit) and no parameter gives the real count; reading the " +
                       std::to_string(complete_frames) + " complete frames the file holds");
    count = complete_frames;
  }
  d.frames = std::min<std::int64_t>(count, complete_frames);
  if (d.frames < count)
    warnings.push_back("file truncated: " + std::to_string(count) + " frames declared, " + std::to_string(d.frames) +
                       " complete frames present; reading those");
  if (!(std::isfinite(format.rate) && format.rate > 0))
    throw ReadError(name, "point rate: expected a positive number of Hz, found " + std::to_string(format.rate));
  if (!format.float_storage && format.scale == 0)
    throw ReadError(name, "POINT:SCALE is 0 for int16 storage (all coordinates would be 0)");
  if (d.frames > std::numeric_limits<int>::max()) throw ReadError(name, "more frames than supported");
  return d;
}

// POINT:UNITS into rec.units; returns metres per stored unit (mm when not recognised).
double pointUnit(const C3dParameters& params, Recording& rec) {
  std::vector<std::string> unit_strings = params.strings("POINT", "UNITS");
  rec.units = unit_strings.empty() ? std::string() : unit_strings[0];
  if (unit_strings.size() > 1 && std::any_of(unit_strings.begin(), unit_strings.end(),
                                             [&](const std::string& u) { return u != unit_strings[0]; }))
    rec.warnings.push_back("POINT:UNITS holds different units per point; using the first ('" + rec.units + "')");
  double unit_m = metresPerUnit(rec.units);
  if (unit_m == 0) {
    rec.warnings.push_back("POINT:UNITS '" + rec.units + "' " + (rec.units.empty() ? "missing" : "not recognised") +
                           "; assuming mm");
    unit_m = 0.001;
  }
  return unit_m;
}

// One label a point: empty ones named P<n>, repeated ones given a suffix (_2, _3...).
std::vector<std::string> uniqueLabels(std::vector<std::string> labels, std::vector<std::string>& warnings) {
  std::map<std::string, int> seen;
  std::vector<std::string> duplicates;
  for (std::size_t i = 0; i < labels.size(); ++i) {
    std::string& l = labels[i];
    if (l.empty()) l = "P" + std::to_string(i + 1);
    int& n = seen[l];
    if (++n > 1) {
      std::string candidate;
      int k = n;
      do candidate = l + "_" + std::to_string(k++);
      while (seen.count(candidate));
      duplicates.push_back(l + " -> " + candidate);
      l = candidate;
      seen[l] = 1;
    }
  }
  if (!duplicates.empty()) {
    std::string list;
    for (auto& d : duplicates) list += (list.empty() ? "" : ", ") + d;
    warnings.push_back("duplicate point labels renamed: " + list);
  }
  return labels;
}

void decodePointData(std::span<const std::uint8_t> bytes, C3dProcessor processor, const PointFormat& format,
                     const DataSection& data, double unit_m, analysis::MarkerSequence& seq,
                     std::vector<std::string>& warnings) {
  const int nframes = static_cast<int>(data.frames);
  const int points = format.points;
  seq.positions.resize(nframes, 3 * points);
  seq.missing.resize(nframes, points);
  seq.residual.resize(nframes, points);
  if (nframes <= 0 || points <= 0) return;
  PointLayout layout;
  layout.data = bytes.data() + (data.data_block - 1) * block;
  layout.frame_bytes = data.frame_bytes;
  layout.frames = nframes;
  layout.points = points;
  layout.coordinate_scale = format.float_storage ? unit_m : std::abs(format.scale) * unit_m;
  layout.residual_scale = std::abs(format.scale) * unit_m;
  std::int64_t zero_gaps = 0;
  switch (processor) {
    case C3dProcessor::intel: zero_gaps = decodePointsFor<C3dProcessor::intel>(format.float_storage, layout, seq); break;
    case C3dProcessor::dec: zero_gaps = decodePointsFor<C3dProcessor::dec>(format.float_storage, layout, seq); break;
    case C3dProcessor::mips: zero_gaps = decodePointsFor<C3dProcessor::mips>(format.float_storage, layout, seq); break;
  }
  if (zero_gaps > 0)
    warnings.push_back(std::to_string(zero_gaps) + " samples stored as (0,0,0) with word 4 = 0 read as missing");
}

// EVENT:TIMES with its labels, contexts, descriptions and subjects; without it, the header events.
std::vector<RecordingEvent> readEvents(const C3dParameters& params, const C3dHeader& header) {
  std::vector<RecordingEvent> events;
  const C3dParameter* times = params.find("EVENT", "TIMES");
  if (!times || times->numbers.empty()) {
    for (const auto& he : header.events) events.push_back({he.label, std::string(), he.time_s, std::string(), std::string()});
    return events;
  }
  std::vector<std::string> ev_labels = params.strings("EVENT", "LABELS");
  std::vector<std::string> ev_contexts = params.strings("EVENT", "CONTEXTS");
  std::vector<std::string> ev_descriptions = params.strings("EVENT", "DESCRIPTIONS");
  std::vector<std::string> ev_subjects = params.strings("EVENT", "SUBJECTS");
  const double used_events = params.number("EVENT", "USED", -1);
  // TIMES is (2, USED); some writers (BTK-rewritten FunctionalWalk.c3d) store it flat as 2*USED values.
  const bool two_rows = (times->dims.size() >= 2 && times->dims[0] == 2) ||
                        (used_events > 0 && times->numbers.size() == 2 * static_cast<std::size_t>(used_events));
  std::size_t n = two_rows ? times->numbers.size() / 2 : times->numbers.size();
  if (used_events >= 0 && static_cast<std::size_t>(used_events) < n) n = static_cast<std::size_t>(used_events);
  for (std::size_t i = 0; i < n; ++i) {
    RecordingEvent e;
    // TIMES(1,i) whole minutes, TIMES(2,i) seconds: the time is their sum.
    e.time_s = two_rows ? times->numbers[2 * i] * 60.0 + times->numbers[2 * i + 1] : times->numbers[i];
    e.label = i < ev_labels.size() ? ev_labels[i] : std::string();
    e.context = i < ev_contexts.size() ? ev_contexts[i] : std::string();
    e.description = i < ev_descriptions.size() ? ev_descriptions[i] : std::string();
    e.subject = i < ev_subjects.size() ? ev_subjects[i] : std::string();
    events.push_back(std::move(e));
  }
  return events;
}

// Every parameter as stored, and the subject, manufacturer and declared up axis.
void readMetadata(const C3dParameters& params, Recording& rec) {
  rec.parameters.reserve(params.all().size());
  for (const C3dParameter& p : params.all()) rec.parameters.push_back({p.group, p.name, p.numbers, p.strings});
  auto firstString = [&](const char* g, const char* n) {
    auto s = params.strings(g, n);
    return s.empty() ? std::string() : s[0];
  };
  rec.subject = firstString("SUBJECTS", "NAMES");
  if (rec.subject.empty()) rec.subject = firstString("SUBJECT", "NAME");
  std::string company = firstString("MANUFACTURER", "COMPANY"), software = firstString("MANUFACTURER", "SOFTWARE");
  rec.manufacturer = company;
  if (!software.empty()) rec.manufacturer += (company.empty() ? "" : " ") + software;
  const std::string y_screen = lower(firstString("POINT", "Y_SCREEN"));
  if (!y_screen.empty() && (y_screen.back() == 'x' || y_screen.back() == 'y' || y_screen.back() == 'z'))
    rec.declared_up_axis = y_screen.back();
}

}  // namespace

Recording C3dReader::read(const std::string& path) {
  const std::string bytes = readTextFile(path);  // regular files only, bounded (TextParsing.h)
  return read(std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size()), path);
}

Recording C3dReader::read(std::span<const std::uint8_t> bytes, const std::string& name) {
  Recording rec;
  rec.file = name;
  rec.format = "c3d";
  const FileStart start = checkStart(bytes, name);
  const C3dNumberDecoder decoder(start.processor);
  rec.processor = C3dNumberDecoder::name(start.processor);
  const C3dHeader header = C3dHeader::parse(bytes.first(block), decoder);
  const C3dParameters params = readParameters(bytes, start, header, decoder, name, rec.warnings);

  PointFormat format = pointFormat(header, params, name, rec.warnings);
  FrameRange range = frameRange(header, params, name, rec.warnings);
  rec.first_frame = static_cast<int>(range.first);
  const DataSection data = dataSection(bytes.size(), header, params, format, range, name, rec.warnings);
  rec.storage = format.float_storage ? "float" : "int";
  const double unit_m = pointUnit(params, rec);

  std::vector<std::string> labels = pointLabels(params);
  if (static_cast<int>(labels.size()) < format.points)
    rec.warnings.push_back("POINT:LABELS holds " + std::to_string(labels.size()) + " labels for " +
                           std::to_string(format.points) + " points; the rest are named P<n>");
  labels.resize(static_cast<std::size_t>(format.points));
  analysis::MarkerSequence& seq = rec.markers;
  seq.labels = uniqueLabels(labels, rec.warnings);
  seq.rate_hz = format.rate;
  decodePointData(bytes, start.processor, format, data, unit_m, seq, rec.warnings);
  rec.quantities = pointQuantities(params, labels, seq, unit_m);  // by the stored labels, before renaming

  rec.events = readEvents(params, header);
  readMetadata(params, rec);
  replaceInvalidUtf8(rec);
  return rec;
}

}  // namespace aspace::acquisition

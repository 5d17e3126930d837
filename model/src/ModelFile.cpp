#include "aspace/model/ModelFile.h"

#include <algorithm>
#include <cmath>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>

#include "aspace/base/Crc32c.h"
#include "aspace/base/RegularFile.h"
#include "aspace/base/Utf8.h"
#include "aspace/model.pb.h"

namespace aspace::model {
namespace {
constexpr std::size_t kHeaderBytes = 16;  // magic + uint64 length
// The checksum trailer: field 22 (payload_crc32c), wire type 5 (fixed32) -> tag bytes 0xB5 0x01,
// then the CRC-32C of the payload before it, little endian.
constexpr unsigned char kCrcTag[2] = {0xB5, 0x01};
constexpr std::size_t kCrcTrailerBytes = 6;
constexpr std::uint32_t kFirstMinorWithChecksum = 4;

std::string hex32(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "0x%08X", v);
  return buf;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// Strings the model carries come from file names and readers: protobuf needs them UTF-8.
std::string utf8(std::string s) {
  base::Utf8::replaceInvalid(s);
  return s;
}

void requireFinite(const Eigen::MatrixXd& m, const std::string& field, const std::string& name) {
  for (Eigen::Index i = 0; i < m.size(); ++i)
    if (!std::isfinite(m.data()[i]))
      throw ModelFileError(name, field + ": expected finite values, found " + number(m.data()[i]) + " at value " +
                                     std::to_string(i));
}

// The contents must be a model the tracker can use: a NaN mean or a negative eigenvalue parses
// fine and gives a wrong phase, so they are refused here, naming the field.
void validate(const analysis::ActionModel& model, const std::string& name) {
  requireFinite(model.mean, "mean", name);
  requireFinite(model.eigenvectors, "eigenvectors", name);
  requireFinite(model.eigenvalues, "eigenvalues", name);
  const Eigen::VectorXd& ev = model.eigenvalues;
  for (Eigen::Index k = 0; k < ev.size(); ++k) {
    if (ev(k) < 0)
      throw ModelFileError(name, "eigenvalues[" + std::to_string(k) + "]: expected >= 0 (a variance), found " + number(ev(k)));
    if (k < model.m && !(ev(k) > 0))
      throw ModelFileError(name, "eigenvalues[" + std::to_string(k) + "]: expected > 0 for the " + std::to_string(model.m) +
                                     " retained dimensions, found " + number(ev(k)));
    if (k > 0 && ev(k) > ev(k - 1) * (1 + 1e-9) + 1e-300)
      throw ModelFileError(name, "eigenvalues: expected descending order, found " + number(ev(k - 1)) + " then " +
                                     number(ev(k)) + " at " + std::to_string(k));
  }
  // Columns of E must be orthonormal: the projection and its inverse assume it.
  const Eigen::MatrixXd gram = model.eigenvectors.transpose() * model.eigenvectors;
  const double off = (gram - Eigen::MatrixXd::Identity(gram.rows(), gram.cols())).cwiseAbs().maxCoeff();
  if (!(off <= 1e-6))
    throw ModelFileError(name, "eigenvectors: expected an orthonormal basis, found |E^T E - I| up to " + number(off));
  if (!std::isfinite(model.varianceThreshold) || !(model.varianceThreshold > 0) || model.varianceThreshold > 1)
    throw ModelFileError(name, "variance_threshold: expected a value in (0, 1], found " + number(model.varianceThreshold));
  for (std::size_t k = 0; k < model.keyFrames.size(); ++k) {
    const auto& kf = model.keyFrames[k];
    const std::string field = "key_frames[" + std::to_string(k) + "]";
    if (!(kf.p >= 0 && kf.p < 1) || !(kf.arc >= 0 && kf.arc < 1))
      throw ModelFileError(name, field + ": expected p and arc in [0, 1), found p " + number(kf.p) + ", arc " + number(kf.arc));
    requireFinite(kf.coords, field + ".coords", name);
    if (!std::isfinite(kf.gaitCyclePercent) || !std::isfinite(kf.gaitCycleSpreadPercent))
      throw ModelFileError(name, field + ": expected finite gait-cycle percentages");
  }
  requireFinite(model.meanManifold, "mean_manifold", name);
  requireFinite(model.mahalanobisProfile, "mahalanobis_profile", name);
}

void putMatrix(const Eigen::MatrixXd& m, proto::ModelMatrix* out) {
  out->set_rows(static_cast<std::uint32_t>(m.rows()));
  out->set_cols(static_cast<std::uint32_t>(m.cols()));
  out->mutable_values()->Reserve(static_cast<int>(m.size()));
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out->add_values(m(r, c));
}

template <class Repeated>
Eigen::VectorXd toVector(const Repeated& values) {
  Eigen::VectorXd v(values.size());
  for (int i = 0; i < values.size(); ++i) v(i) = values.Get(i);
  return v;
}

template <class Repeated>
void putVector(const Eigen::VectorXd& v, Repeated* out) {
  out->Reserve(static_cast<int>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) out->Add(v(i));
}

std::string sizeError(const std::string& field, std::uint64_t expected, std::uint64_t found) {
  return field + ": expected " + std::to_string(expected) + " values, found " + std::to_string(found);
}

Eigen::MatrixXd toMatrix(const proto::ModelMatrix& m, const std::string& field, const std::string& name) {
  // Check the stated shape against the values actually present: no allocation from a corrupt count.
  const std::uint64_t expected = std::uint64_t(m.rows()) * std::uint64_t(m.cols());
  if (expected != static_cast<std::uint64_t>(m.values_size()))
    throw ModelFileError(name, sizeError(field + " (" + std::to_string(m.rows()) + " x " +
                                             std::to_string(m.cols()) + ")", expected, m.values_size()));
  Eigen::MatrixXd out(m.rows(), m.cols());
  int i = 0;
  for (Eigen::Index r = 0; r < out.rows(); ++r)
    for (Eigen::Index c = 0; c < out.cols(); ++c) out(r, c) = m.values(i++);
  return out;
}

void putHeelPeak(const analysis::HeelPeakPhase& h, proto::ModelHeelPeak* out) {
  if (!h.known()) return;  // strides = 0 says "unknown"
  out->set_phase(h.phase);
  out->set_sd(h.sd);
  out->set_strides(static_cast<std::uint32_t>(h.strides));
}

analysis::HeelPeakPhase toHeelPeak(const proto::ModelHeelPeak& in, const std::string& field, const std::string& name) {
  analysis::HeelPeakPhase h;
  if (in.strides() == 0) return h;
  if (!(in.phase() >= 0 && in.phase() < 1) || !(in.sd() >= 0) || !std::isfinite(in.sd()))
    throw ModelFileError(name, field + ": expected phase in [0, 1) and a finite SD >= 0, found phase " +
                                   std::to_string(in.phase()) + ", SD " + std::to_string(in.sd()));
  h.phase = in.phase();
  h.sd = in.sd();
  h.strides = static_cast<int>(std::min<std::uint32_t>(in.strides(), 1u << 30));
  return h;
}

/// The model's fields, and (1.5) its variants' as nested messages of the same type.
void fillFile(const analysis::ActionModel& model, proto::ActionModelFile& file) {
  file.mutable_version()->set_major(ModelFile::kMajorVersion);
  file.mutable_version()->set_minor(ModelFile::kMinorVersion);
  file.set_variant(utf8(model.variant));
  for (const auto& n : model.dimensionNames) file.add_dimension_names(utf8(n));
  putVector(model.mean, file.mutable_mean());
  putMatrix(model.eigenvectors, file.mutable_eigenvectors());
  putVector(model.eigenvalues, file.mutable_eigenvalues());
  file.set_m(static_cast<std::uint32_t>(model.m));
  file.set_variance_threshold(model.varianceThreshold);
  file.set_posture_count(static_cast<std::uint64_t>(model.postureCount));
  for (const auto& k : model.keyFrames) {
    auto* out = file.add_key_frames();
    out->set_p(k.p);
    out->set_arc(k.arc);
    putVector(k.coords, out->mutable_coords());
    out->set_gait_cycle_percent(k.gaitCyclePercent);
    out->set_gait_cycle_spread_percent(k.gaitCycleSpreadPercent);
  }
  file.mutable_key_frame_rule()->set_min_prominence(model.keyFrameRule.minProminence);
  file.mutable_key_frame_rule()->set_min_separation(model.keyFrameRule.minSeparation);
  file.mutable_key_frame_rule()->set_min_key_frames(static_cast<std::uint32_t>(model.keyFrameRule.minKeyFrames));
  putMatrix(model.meanManifold, file.mutable_mean_manifold());
  putVector(model.mahalanobisProfile, file.mutable_mahalanobis_profile());
  for (const auto& f : model.files) file.add_files(utf8(f));
  file.set_strides_used(static_cast<std::uint32_t>(model.stridesUsed));
  putHeelPeak(model.rightHeelPeak, file.mutable_right_heel_peak());
  putHeelPeak(model.leftHeelPeak, file.mutable_left_heel_peak());
  putHeelPeak(model.rightHeelTrough, file.mutable_right_heel_trough());
  putHeelPeak(model.leftHeelTrough, file.mutable_left_heel_trough());
  if (model.stability.resamples > 0) {
    auto* st = file.mutable_stability();
    st->set_resamples(static_cast<std::uint32_t>(model.stability.resamples));
    for (int v : model.stability.m) st->add_m(static_cast<std::uint32_t>(v));
    for (int v : model.stability.keyFrameCounts) st->add_key_frame_counts(static_cast<std::uint32_t>(v));
    for (double v : model.stability.explainedVariance) st->add_explained_variance(v);
    for (const auto& k : model.stability.keyFrames) {
      auto* out = st->add_key_frames();
      out->set_presence(k.presence);
      out->set_low_pct(k.lowPercent);
      out->set_high_pct(k.highPercent);
    }
    st->set_unmatched_key_frames(static_cast<std::uint32_t>(model.stability.unmatchedKeyFrames));
    st->set_min_presence(model.stability.minPresence);
    for (const auto& d : model.stability.dropped) {
      auto* out = st->add_dropped_key_frames();
      out->set_detected_index(static_cast<std::uint32_t>(d.detectedIndex));
      out->set_p(d.p);
      out->set_gait_cycle_percent(d.gaitCyclePercent);
      out->mutable_stability()->set_presence(d.stability.presence);
      out->mutable_stability()->set_low_pct(d.stability.lowPercent);
      out->mutable_stability()->set_high_pct(d.stability.highPercent);
    }
  }
  for (const auto& s : model.skipped) {
    auto* out = file.add_skipped();
    out->set_index(static_cast<std::uint32_t>(s.index));
    out->set_source(utf8(s.source));
    out->set_reason(utf8(s.reason));
  }
  for (const auto& s : model.markerSets) file.add_marker_sets(utf8(s));
  for (const auto& v : model.variants) fillFile(v, *file.add_variants());
}

analysis::ActionModel fromFile(const proto::ActionModelFile& file, const std::string& name);
}  // namespace

std::string ModelFile::encode(const analysis::ActionModel& model) {
  proto::ActionModelFile file;
  fillFile(model, file);
  std::string payload;
  if (!file.SerializeToString(&payload)) throw ModelFileError("(model)", "protobuf serialisation failed");
  const std::uint32_t crc = base::Crc32c::of(payload);
  payload.append(reinterpret_cast<const char*>(kCrcTag), sizeof kCrcTag);
  for (int b = 0; b < 4; ++b) payload.push_back(static_cast<char>((crc >> (8 * b)) & 0xff));
  std::string bytes(kMagic, 8);
  std::uint64_t length = payload.size();
  for (int b = 0; b < 8; ++b) bytes.push_back(static_cast<char>((length >> (8 * b)) & 0xff));
  return bytes + payload;
}

analysis::ActionModel ModelFile::decode(const std::string& bytes, const std::string& name) {
  if (bytes.size() < 8 || std::memcmp(bytes.data(), kMagic, 8) != 0)
    throw ModelFileError(name, "not an aspace model file (expected magic \"ASPCMODL\" in the first 8 bytes)");
  if (bytes.size() < kHeaderBytes)
    throw ModelFileError(name, "truncated: header needs 16 bytes, file has " + std::to_string(bytes.size()));
  std::uint64_t length = 0;
  for (int b = 0; b < 8; ++b) length |= std::uint64_t(static_cast<unsigned char>(bytes[8 + b])) << (8 * b);
  const std::uint64_t present = bytes.size() - kHeaderBytes;
  if (present < length)
    throw ModelFileError(name, "truncated: header announces " + std::to_string(length) +
                                   " payload bytes, file has " + std::to_string(present));
  if (present > length)
    throw ModelFileError(name, "trailing data: header announces " + std::to_string(length) +
                                   " payload bytes, file has " + std::to_string(present));
  if (length > static_cast<std::uint64_t>(std::numeric_limits<int>::max()))
    throw ModelFileError(name, "payload of " + std::to_string(length) + " bytes exceeds the 2 GiB protobuf limit");
  // Checksum first (1.4 and later): a damaged file is called damaged, whatever it would parse as.
  const auto* payload = reinterpret_cast<const unsigned char*>(bytes.data() + kHeaderBytes);
  bool trailer = false, crc_ok = false;
  std::uint32_t stored = 0, computed = 0;
  if (length >= kCrcTrailerBytes && std::memcmp(payload + length - kCrcTrailerBytes, kCrcTag, 2) == 0) {
    trailer = true;
    for (int b = 0; b < 4; ++b) stored |= std::uint32_t(payload[length - 4 + b]) << (8 * b);
    computed = base::Crc32c::of(payload, length - kCrcTrailerBytes);
    crc_ok = stored == computed;
  }
  const std::string damaged = "checksum mismatch: stored " + hex32(stored) + ", computed " + hex32(computed) +
                              " (the file is damaged)";
  proto::ActionModelFile file;
  if (!file.ParseFromArray(payload, static_cast<int>(length)))
    throw ModelFileError(name, trailer && !crc_ok ? damaged : "payload is not a valid aspace.proto.ActionModelFile message");
  if (!crc_ok) {
    // An older file has no checksum (its last bytes can look like the tag by chance: then it parses
    // without field 20). A newer one must carry it.
    const bool newer = file.version().major() == kMajorVersion && file.version().minor() >= kFirstMinorWithChecksum;
    if (file.payload_crc32c() != 0 || (trailer && newer)) throw ModelFileError(name, damaged);
    if (newer)
      throw ModelFileError(name, "checksum missing: a model file of version 1." + std::to_string(file.version().minor()) +
                                     " ends with its CRC-32C (the file is damaged)");
  }
  if (!file.has_version())
    throw ModelFileError(name, "schema version missing (expected major " + std::to_string(kMajorVersion) + ")");
  if (file.version().major() != kMajorVersion)
    throw ModelFileError(name, "schema major version " + std::to_string(file.version().major()) +
                                   ", this reader understands major " + std::to_string(kMajorVersion));
  return fromFile(file, name);
}

namespace {
/// One model of the file (the file's own, or one of its variants: the checksum covers the whole
/// payload, so a variant carries none of its own).
analysis::ActionModel fromFile(const proto::ActionModelFile& file, const std::string& name) {
  analysis::ActionModel model;
  model.variant = file.variant();
  model.dimensionNames.assign(file.dimension_names().begin(), file.dimension_names().end());
  model.mean = toVector(file.mean());
  const std::uint64_t n = model.mean.size();
  if (n == 0) throw ModelFileError(name, "mean: expected at least 1 value, found 0");
  if (!model.dimensionNames.empty() && model.dimensionNames.size() != n)
    throw ModelFileError(name, "dimension_names: expected " + std::to_string(n) + " names, found " +
                                   std::to_string(model.dimensionNames.size()));
  model.eigenvectors = toMatrix(file.eigenvectors(), "eigenvectors", name);
  if (std::uint64_t(model.eigenvectors.rows()) != n || std::uint64_t(model.eigenvectors.cols()) != n)
    throw ModelFileError(name, "eigenvectors: expected " + std::to_string(n) + " x " + std::to_string(n) +
                                   ", found " + std::to_string(model.eigenvectors.rows()) + " x " +
                                   std::to_string(model.eigenvectors.cols()));
  model.eigenvalues = toVector(file.eigenvalues());
  if (std::uint64_t(model.eigenvalues.size()) != n)
    throw ModelFileError(name, sizeError("eigenvalues", n, model.eigenvalues.size()));
  if (file.m() < 1 || file.m() > n)
    throw ModelFileError(name, "m: expected 1.." + std::to_string(n) + ", found " + std::to_string(file.m()));
  model.m = static_cast<int>(file.m());
  model.varianceThreshold = file.variance_threshold();
  model.postureCount = static_cast<long long>(file.posture_count());
  for (int k = 0; k < file.key_frames_size(); ++k) {
    const auto& in = file.key_frames(k);
    analysis::ActionModel::KeyFrame kf;
    kf.p = in.p();
    kf.arc = in.arc();
    kf.coords = toVector(in.coords());
    if (kf.coords.size() != model.m)
      throw ModelFileError(name, sizeError("key_frames[" + std::to_string(k) + "].coords", model.m, kf.coords.size()));
    kf.gaitCyclePercent = in.gait_cycle_percent();
    kf.gaitCycleSpreadPercent = in.gait_cycle_spread_percent();
    model.keyFrames.push_back(std::move(kf));
  }
  model.keyFrameRule.minProminence = file.key_frame_rule().min_prominence();
  model.keyFrameRule.minSeparation = file.key_frame_rule().min_separation();
  model.keyFrameRule.minKeyFrames = static_cast<int>(file.key_frame_rule().min_key_frames());
  model.meanManifold = toMatrix(file.mean_manifold(), "mean_manifold", name);
  if (model.meanManifold.size() != 0 && model.meanManifold.cols() != model.m)
    throw ModelFileError(name, "mean_manifold: expected " + std::to_string(model.m) + " columns, found " +
                                   std::to_string(model.meanManifold.cols()));
  model.mahalanobisProfile = toVector(file.mahalanobis_profile());
  if (model.mahalanobisProfile.size() != model.meanManifold.rows())
    throw ModelFileError(name, sizeError("mahalanobis_profile", model.meanManifold.rows(), model.mahalanobisProfile.size()));
  model.files.assign(file.files().begin(), file.files().end());
  model.stridesUsed = static_cast<int>(file.strides_used());
  for (const auto& s : file.skipped()) model.skipped.push_back({static_cast<int>(s.index()), s.source(), s.reason()});
  model.markerSets.assign(file.marker_sets().begin(), file.marker_sets().end());
  model.rightHeelPeak = toHeelPeak(file.right_heel_peak(), "right_heel_peak", name);
  model.leftHeelPeak = toHeelPeak(file.left_heel_peak(), "left_heel_peak", name);
  model.rightHeelTrough = toHeelPeak(file.right_heel_trough(), "right_heel_trough", name);
  model.leftHeelTrough = toHeelPeak(file.left_heel_trough(), "left_heel_trough", name);
  if (file.has_stability() && file.stability().resamples() > 0) {
    const auto& st = file.stability();
    if (st.resamples() > (1u << 20)) throw ModelFileError(name, "stability.resamples " + std::to_string(st.resamples()) + " is absurd (at most 1048576)");
    auto& out = model.stability;
    out.resamples = static_cast<int>(st.resamples());
    for (auto v : st.m()) out.m.push_back(static_cast<int>(std::min<std::uint32_t>(v, 1u << 20)));
    for (auto v : st.key_frame_counts()) out.keyFrameCounts.push_back(static_cast<int>(std::min<std::uint32_t>(v, 1u << 20)));
    out.explainedVariance.assign(st.explained_variance().begin(), st.explained_variance().end());
    if (st.key_frames_size() != static_cast<int>(model.keyFrames.size()))
      throw ModelFileError(name, sizeError("stability.key_frames", model.keyFrames.size(), static_cast<std::uint64_t>(st.key_frames_size())));
    for (const auto& k : st.key_frames()) {
      if (!(k.presence() >= 0 && k.presence() <= 1) || !std::isfinite(k.low_pct()) || !std::isfinite(k.high_pct()))
        throw ModelFileError(name, "stability.key_frames: presence outside [0, 1] or a non-finite position");
      out.keyFrames.push_back({k.presence(), k.low_pct(), k.high_pct()});
    }
    out.unmatchedKeyFrames = static_cast<int>(std::min<std::uint32_t>(st.unmatched_key_frames(), 1u << 30));
    if (!(st.min_presence() >= 0 && st.min_presence() <= 1))
      throw ModelFileError(name, "stability.min_presence: expected a share in [0, 1], found " + std::to_string(st.min_presence()));
    out.minPresence = st.min_presence();
    if (st.dropped_key_frames_size() > 0 && out.minPresence == 0)
      throw ModelFileError(name, "stability.dropped_key_frames: " + std::to_string(st.dropped_key_frames_size()) +
                                     " dropped key-frame(s) but no presence rule (min_presence 0)");
    const std::uint64_t detected = model.keyFrames.size() + static_cast<std::uint64_t>(st.dropped_key_frames_size());
    long long previous = -1;
    for (const auto& d : st.dropped_key_frames()) {
      const auto& k = d.stability();
      if (d.detected_index() >= detected || static_cast<long long>(d.detected_index()) <= previous)
        throw ModelFileError(name, "stability.dropped_key_frames: detected_index " + std::to_string(d.detected_index()) +
                                       " out of order or not below the " + std::to_string(detected) + " detected key-frames");
      if (!(d.p() >= 0 && d.p() < 1) || !std::isfinite(d.gait_cycle_percent()) || !(k.presence() >= 0 && k.presence() <= 1) ||
          !std::isfinite(k.low_pct()) || !std::isfinite(k.high_pct()))
        throw ModelFileError(name, "stability.dropped_key_frames: p outside [0, 1), presence outside [0, 1] or a non-finite position");
      previous = d.detected_index();
      out.dropped.push_back({static_cast<int>(d.detected_index()), d.p(), d.gait_cycle_percent(),
                             {k.presence(), k.low_pct(), k.high_pct()}});
    }
  }
  validate(model, name);
  for (int i = 0; i < file.variants_size(); ++i) {
    const std::string field = name + ": variants[" + std::to_string(i) + "]";
    const auto& v = file.variants(i);
    if (v.variants_size() > 0) throw ModelFileError(field, "a variant carries variants of its own (one level only)");
    if (v.variant() == file.variant() || model.withVariant(v.variant()))
      throw ModelFileError(field, "variant '" + v.variant() + "' given twice");
    model.variants.push_back(fromFile(v, field));
  }
  return model;
}
}  // namespace

void ModelFile::save(const analysis::ActionModel& model, const std::string& path) {
  const std::string bytes = encode(model);
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) throw ModelFileError(path, "cannot open " + temporary + " for writing");
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.flush();
    if (!out) throw ModelFileError(path, "write failed after " + std::to_string(bytes.size()) + " bytes");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw ModelFileError(path, "cannot rename " + temporary + " to the model file");
  }
}

analysis::ActionModel ModelFile::load(const std::string& path) {
  std::string bytes;
  try {
    bytes = base::RegularFile::read(path, kMaxFileBytes, "model file");  // never a FIFO, device or directory
  } catch (const base::FileError& e) {
    throw ModelFileError(e.file(), e.reason());
  }
  return decode(bytes, path);
}

}  // namespace aspace::model

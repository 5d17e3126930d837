#include "aspace/acquisition/SubjectSplit.h"

#include <algorithm>

#include "aspace/acquisition/ReadError.h"
#include "aspace/analysis/LabelNormaliser.h"

namespace aspace::acquisition {
namespace {

// A prefix names a subject when at least this many labels carry it (one stray "Force:Fz" does not).
constexpr int kMinLabelsPerSubject = 3;

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == ' ' || s.back() == '\0')) s.pop_back();
  while (!s.empty() && s.front() == ' ') s.erase(s.begin());
  return s;
}

Recording part(const Recording& r, const std::string& subject, const std::vector<int>& markers) {
  Recording out;
  out.file = r.file;
  out.format = r.format;
  out.processor = r.processor;
  out.storage = r.storage;
  out.units = r.units;
  out.first_frame = r.first_frame;
  out.subject = subject;
  out.manufacturer = r.manufacturer;
  out.declared_up_axis = r.declared_up_axis;
  out.warnings = r.warnings;
  out.rate_assumed = r.rate_assumed;
  const auto& in = r.markers;
  auto& m = out.markers;
  m.rate_hz = in.rate_hz;
  for (int k : markers) m.labels.push_back(in.labels[static_cast<std::size_t>(k)]);
  m.positions.resize(in.frameCount(), 3 * static_cast<Eigen::Index>(markers.size()));
  m.missing.resize(in.frameCount(), static_cast<Eigen::Index>(markers.size()));
  const bool residuals = in.residual.rows() == in.frameCount() && in.residual.cols() == in.markerCount();
  if (residuals) m.residual.resize(in.frameCount(), static_cast<Eigen::Index>(markers.size()));
  for (std::size_t c = 0; c < markers.size(); ++c) {
    const int k = markers[c];
    const auto col = static_cast<Eigen::Index>(c);
    m.positions.middleCols(3 * col, 3) = in.positions.middleCols(3 * k, 3);
    m.missing.col(col) = in.missing.col(k);
    if (residuals) m.residual.col(col) = in.residual.col(k);
  }
  for (const auto& e : r.events)
    if (e.subject.empty() || trimmed(e.subject) == subject) out.events.push_back(e);
  out.parameters = r.parameters;
  // Model outputs stored as points (C3D angles, forces, ...) go with the subject whose labels they
  // carry, as its markers do; skeleton orientations column by column (one quaternion a marker).
  const auto& q = r.quantities;
  std::vector<std::size_t> picked;
  for (std::size_t i = 0; i < q.labels.size(); ++i)
    if (std::find(m.labels.begin(), m.labels.end(), q.labels[i]) != m.labels.end()) picked.push_back(i);
  out.quantities.values.resize(q.values.rows(), 3 * static_cast<Eigen::Index>(picked.size()));
  for (std::size_t c = 0; c < picked.size(); ++c) {
    const std::size_t i = picked[c];
    out.quantities.labels.push_back(q.labels[i]);
    out.quantities.kinds.push_back(q.kinds[i]);
    out.quantities.units.push_back(q.units[i]);
    out.quantities.values.middleCols(3 * static_cast<Eigen::Index>(c), 3) = q.values.middleCols(3 * static_cast<Eigen::Index>(i), 3);
  }
  const auto& o = r.orientations;
  if (!o.empty() && o.rotations.cols() == 4 * in.markerCount() && o.rest.rows() == in.markerCount()) {
    out.orientations.rotations.resize(o.rotations.rows(), 4 * static_cast<Eigen::Index>(markers.size()));
    out.orientations.rest.resize(static_cast<Eigen::Index>(markers.size()), 3);
    for (std::size_t c = 0; c < markers.size(); ++c) {
      out.orientations.rotations.middleCols(4 * static_cast<Eigen::Index>(c), 4) = o.rotations.middleCols(4 * markers[c], 4);
      out.orientations.rest.row(static_cast<Eigen::Index>(c)) = o.rest.row(markers[c]);
    }
  }
  return out;
}

}  // namespace

std::vector<std::string> subjectsOf(const Recording& r) {
  std::vector<std::string> names;
  std::vector<int> counts;
  for (const auto& label : r.markers.labels) {
    const std::string s = trimmed(std::string(analysis::LabelNormaliser::subject(label)));
    if (s.empty()) continue;
    const auto it = std::find(names.begin(), names.end(), s);
    if (it == names.end()) {
      names.push_back(s);
      counts.push_back(1);
    } else {
      ++counts[static_cast<std::size_t>(it - names.begin())];
    }
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < names.size(); ++i)
    if (counts[i] >= kMinLabelsPerSubject) out.push_back(names[i]);
  return out;
}

std::vector<Recording> splitSubjects(const Recording& r) {
  const std::vector<std::string> subjects = subjectsOf(r);
  if (subjects.size() < 2) {
    Recording whole = r;
    if (whole.subject.empty() && subjects.size() == 1) whole.subject = subjects[0];
    return {std::move(whole)};
  }
  std::vector<Recording> out;
  int unowned = 0;
  std::vector<std::vector<int>> members(subjects.size());
  for (int k = 0; k < r.markers.markerCount(); ++k) {
    const std::string s = trimmed(std::string(analysis::LabelNormaliser::subject(r.markers.labels[static_cast<std::size_t>(k)])));
    const auto it = std::find(subjects.begin(), subjects.end(), s);
    if (it == subjects.end()) {
      ++unowned;
      continue;
    }
    members[static_cast<std::size_t>(it - subjects.begin())].push_back(k);
  }
  for (std::size_t i = 0; i < subjects.size(); ++i) {
    out.push_back(part(r, subjects[i], members[i]));
    out.back().warnings.push_back("subject " + subjects[i] + " of " + std::to_string(subjects.size()) + " in the file (" +
                                  std::to_string(members[i].size()) + " markers)" +
                                  (unowned ? "; " + std::to_string(unowned) + " labels without a subject prefix left out"
                                           : std::string()));
  }
  return out;
}

Recording subjectPart(const Recording& r, const std::string& subject) {
  std::vector<Recording> parts = splitSubjects(r);
  for (auto& p : parts)
    if (p.subject == subject) return std::move(p);
  std::string have;
  for (const auto& p : parts) have += (have.empty() ? "" : ", ") + (p.subject.empty() ? std::string("(none)") : p.subject);
  throw ReadError(r.file, "no subject '" + subject + "' in the file (subjects: " + have + ")");
}

}  // namespace aspace::acquisition

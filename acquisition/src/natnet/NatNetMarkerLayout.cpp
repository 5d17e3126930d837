#include "aspace/acquisition/natnet/NatNetMarkerLayout.h"

#include <cmath>
#include <limits>
#include <map>
#include <set>

namespace aspace::acquisition::natnet {
namespace {

bool isAggregateSet(const std::string& name) {
  // Motive lists every labelled marker once more in a set called "all".
  return name.size() == 3 && (name[0] | 0x20) == 'a' && (name[1] | 0x20) == 'l' && (name[2] | 0x20) == 'l';
}

std::string slotLabel(const std::string& asset, const std::string& marker) {
  std::string name = marker;
  if (name.size() > asset.size() + 1 && name.compare(0, asset.size(), asset) == 0 &&
      (name[asset.size()] == '_' || name[asset.size()] == ':'))
    name.erase(0, asset.size() + 1);
  return asset + ":" + name;
}

std::uint32_t key(std::uint16_t model, std::uint16_t marker) { return (std::uint32_t(model) << 16) | marker; }

}  // namespace

NatNetMarkerLayout::NatNetMarkerLayout(const ModelDefinitions& definitions) {
  // Model ids of the assets a marker set can belong to: rigid bodies and skeletons, by name.
  std::map<std::string, std::int32_t> asset_ids;
  std::vector<const RigidBodyDescription*> rigid_bodies;
  for (const Dataset& d : definitions.datasets) {
    if (const auto* rb = std::get_if<RigidBodyDescription>(&d)) {
      asset_ids.emplace(rb->name, rb->id);
      rigid_bodies.push_back(rb);
    } else if (const auto* sk = std::get_if<SkeletonDescription>(&d)) {
      asset_ids.emplace(sk->name, sk->id);
      skeletons_.push_back(sk->name);
    }
  }
  std::set<std::string> seen_labels, described_sets;
  auto add = [&](const std::string& label) -> int {
    if (!seen_labels.insert(label).second) {
      warnings_.push_back("marker '" + label + "' is described twice; the second is ignored");
      return -1;
    }
    labels_.push_back(label);
    return static_cast<int>(labels_.size()) - 1;
  };
  for (const Dataset& d : definitions.datasets) {
    const auto* set = std::get_if<MarkerSetDescription>(&d);
    if (!set || isAggregateSet(set->name)) continue;
    described_sets.insert(set->name);
    const auto asset = asset_ids.find(set->name);
    const bool by_id = asset != asset_ids.end() && asset->second > 0 && asset->second <= 0xFFFF;
    SetSlots from_data{set->name, static_cast<int>(labels_.size()), 0};
    for (std::size_t k = 0; k < set->markers.size(); ++k) {
      const int slot = add(slotLabel(set->name, set->markers[k]));
      if (slot < 0) continue;
      if (by_id && k < 0xFFFF)
        slot_by_id_.emplace(key(static_cast<std::uint16_t>(asset->second), static_cast<std::uint16_t>(k + 1)), slot);
      ++from_data.count;
    }
    if (!by_id && from_data.count == static_cast<int>(set->markers.size())) by_set_data_.push_back(from_data);
    else if (!by_id) warnings_.push_back("marker set '" + set->name + "' has repeated labels; its frame data are not used");
  }
  // A rigid body without a marker set of its name (NatNet 3.0 describes its markers itself).
  for (const RigidBodyDescription* rb : rigid_bodies) {
    if (described_sets.count(rb->name) || rb->id <= 0 || rb->id > 0xFFFF) continue;
    for (std::size_t k = 0; k < rb->markers.size() && k < 0xFFFF; ++k) {
      const std::string name = rb->markers[k].name.empty() ? "Marker" + std::to_string(k + 1) : rb->markers[k].name;
      const int slot = add(slotLabel(rb->name, name));
      if (slot >= 0) slot_by_id_.emplace(key(static_cast<std::uint16_t>(rb->id), static_cast<std::uint16_t>(k + 1)), slot);
    }
  }
}

int NatNetMarkerLayout::slotOf(std::uint16_t model_id, std::uint16_t marker_id) const {
  const auto it = slot_by_id_.find(key(model_id, marker_id));
  return it == slot_by_id_.end() ? -1 : it->second;
}

bool NatNetMarkerLayout::sameAs(const NatNetMarkerLayout& other) const {
  if (labels_ != other.labels_ || slot_by_id_ != other.slot_by_id_ || by_set_data_.size() != other.by_set_data_.size())
    return false;
  for (std::size_t k = 0; k < by_set_data_.size(); ++k)
    if (by_set_data_[k].name != other.by_set_data_[k].name || by_set_data_[k].first_slot != other.by_set_data_[k].first_slot ||
        by_set_data_[k].count != other.by_set_data_[k].count)
      return false;
  return true;
}

NatNetMarkerLayout::FillCounts NatNetMarkerLayout::fill(const FrameOfData& frame, proto::MarkerFrame& out) const {
  const int n = static_cast<int>(labels_.size());
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  auto* xyz = out.mutable_xyz();
  auto* missing = out.mutable_missing();
  auto* residual = out.mutable_residual();
  xyz->Resize(3 * n, kNaN);  // Resize keeps capacity: nothing allocated once sized
  missing->Resize(n, true);
  residual->Resize(n, -1.0f);
  float* p = xyz->mutable_data();
  for (int k = 0; k < 3 * n; ++k) p[k] = kNaN;
  for (int k = 0; k < n; ++k) missing->Set(k, true), residual->Set(k, -1.0f);

  FillCounts c;
  for (const LabelledMarker& m : frame.labelled_markers) {
    if (m.modelId() == 0) {
      ++c.unlabelled;
      continue;
    }
    const int slot = slotOf(m.modelId(), m.markerId());
    if (slot < 0) {
      ++c.unknown;
      continue;
    }
    ++c.placed;
    if (m.occluded() || !std::isfinite(m.position.x) || !std::isfinite(m.position.y) || !std::isfinite(m.position.z)) {
      ++c.occluded;
      continue;
    }
    p[3 * slot] = m.position.x, p[3 * slot + 1] = m.position.y, p[3 * slot + 2] = m.position.z;
    missing->Set(slot, false);
    residual->Set(slot, m.residual);
  }
  for (const SetSlots& s : by_set_data_) {
    for (const MarkerSetData& data : frame.marker_sets) {
      if (data.name != s.name) continue;
      const int count = std::min<int>(s.count, static_cast<int>(data.markers.size()));
      for (int k = 0; k < count; ++k) {
        const Vec3& v = data.markers[k];
        // No flags here: a marker Motive did not see has no finite position, or sits at the origin.
        if (!std::isfinite(v.x) || !std::isfinite(v.y) || !std::isfinite(v.z) || (v.x == 0 && v.y == 0 && v.z == 0))
          continue;
        const int slot = s.first_slot + k;
        p[3 * slot] = v.x, p[3 * slot + 1] = v.y, p[3 * slot + 2] = v.z;
        missing->Set(slot, false);
        residual->Set(slot, 0.0f);  // unknown
      }
      break;
    }
  }
  return c;
}

}  // namespace aspace::acquisition::natnet

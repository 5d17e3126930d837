#pragma once
// NatNetMarkerLayout: what a NatNet server's data descriptions say about markers, as aspace's
// fixed per-session layout. Every marker of every marker set (Motive's aggregate set "all"
// excepted) gets one slot, labelled `Asset:Label` ("Marker1" of set "RaceQuad" is
// "RaceQuad:Marker1"; a name already carrying Motive's "Asset_" prefix loses it, so "Bob_LKNE" of
// set "Bob" is "Bob:LKNE"); marker-set resolution downstream ignores the prefix. A frame's
// labelled markers find their slot by model id (the rigid body or skeleton of the set's name) and
// marker id (1-based position in the set); an occluded one, or one the frame does not carry, is
// missing (NaN, flag, residual -1). Sets that name no rigid body or skeleton take their positions
// from the frame's marker-set data.
//
// Inputs: ModelDefinitions, FrameOfData. Outputs: labels, and MarkerFrame xyz/missing/residual.
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "aspace/acquisition/natnet/NatNetMessages.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition::natnet {

class NatNetMarkerLayout {
 public:
  NatNetMarkerLayout() = default;
  explicit NatNetMarkerLayout(const ModelDefinitions& definitions);

  /// Slot labels in frame order ("Asset:Label").
  const std::vector<std::string>& labels() const { return labels_; }
  /// Skeleton names in description order (the subjects of the session).
  const std::vector<std::string>& skeletons() const { return skeletons_; }
  /// Descriptions that could not become slots (a repeated label, say), for the log.
  const std::vector<std::string>& warnings() const { return warnings_; }
  bool empty() const { return labels_.empty(); }
  /// Slot of a labelled marker, -1 when no slot has it.
  int slotOf(std::uint16_t model_id, std::uint16_t marker_id) const;

  struct FillCounts {
    int placed = 0;      ///< labelled markers put in their slot, occluded ones included
    int occluded = 0;    ///< of those, flagged occluded (left missing)
    int unlabelled = 0;  ///< labelled-marker entries of model 0 (Motive's unlabelled markers)
    int unknown = 0;     ///< entries whose model or marker id no slot has
  };
  /// Sets `out`'s xyz, missing and residual (sized to labels(); no allocation once sized).
  FillCounts fill(const FrameOfData& frame, proto::MarkerFrame& out) const;

  /// Same slots, labels and ids (a re-read description that changes nothing).
  bool sameAs(const NatNetMarkerLayout& other) const;

 private:
  struct SetSlots {  // a marker set filled from the frame's marker-set data
    std::string name;
    int first_slot = 0;
    int count = 0;
  };
  std::vector<std::string> labels_;
  std::vector<std::string> skeletons_;
  std::vector<std::string> warnings_;
  std::unordered_map<std::uint32_t, int> slot_by_id_;  // model id << 16 | marker id
  std::vector<SetSlots> by_set_data_;
};

}  // namespace aspace::acquisition::natnet

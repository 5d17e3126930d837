#pragma once
// aspace::analysis — the 12-limb body model of docs/method.md §2-3: limb table, the Eq. 2 angles of a
// limb, relative angles by the limb hierarchy, and the layout of the posture vector.
//
// Posture layout (full body, 37 values): [0] = u (pelvis height / leg length), then for each limb
// k = 0..11 in the order hip, torso, shoulder, neck, left_thigh, right_thigh, left_leg, right_leg,
// left_arm, right_arm, left_forearm, right_forearm: [1+3k] elevation, [2+3k] latitude,
// [3+3k] longitude (radians, relative to the parent limb; the hip limb keeps absolute angles).
// Lower body (16 values): u, then hip, left_thigh, right_thigh, left_leg, right_leg.
#include <Eigen/Core>
#include <array>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "aspace/analysis/Joint.h"

namespace aspace::analysis {

enum class PostureVariant { FullBody, LowerBody };

class BodyModel {
 public:
  struct Limb {
    std::string_view name;
    Joint from;   ///< proximal joint
    Joint to;     ///< distal joint
    int parent;   ///< index into limbs(), -1 for the root limb (hip)
  };
  static constexpr int kLimbCount = 12;

  static const std::array<Limb, kLimbCount>& limbs();
  /// Limb indices used by a variant, in posture order.
  static std::span<const int> limbsOf(PostureVariant variant);
  /// 37 or 16.
  static int postureSize(PostureVariant variant);
  /// "u", or "<limb>.<elevation|latitude|longitude>" for entry `i` of the posture vector.
  static std::string entryName(PostureVariant variant, int i);
  /// "full" / "lower": the short name (`--variant`, `--json` output).
  static std::string_view variantName(PostureVariant variant);
  /// "full-body-37" / "lower-body-16": the tag a model file stores (ActionModel::variant).
  static std::string_view variantTag(PostureVariant variant);
  /// The one rule for reading a variant: its tag or its short name; nullopt for anything else.
  static std::optional<PostureVariant> variantFromName(std::string_view name);
  /// Joints that must be valid for a posture of this variant (bit mask over Joint).
  static std::uint32_t requiredJoints(PostureVariant variant);

  /// Eq. 2 angles (elevation, latitude, longitude) of the segment from `proximal` to `distal`,
  /// y vertical; atan2 with a non-negative second argument: each in [-pi/2, pi/2], 0 for a
  /// zero-length segment, never NaN for finite input.
  static Eigen::Vector3d absoluteAngles(const Eigen::Vector3d& proximal, const Eigen::Vector3d& distal);

  /// Fills `out` (postureSize(variant) values) from heading-normalised joints and u.
  /// Returns false (and fills NaN) when a required joint is missing.
  static bool posture(const JointFrame& joints, double u, PostureVariant variant, double* out);
};

}  // namespace aspace::analysis

#include "aspace/acquisition/AsfSkeleton.h"

#include <array>
#include <cctype>
#include <cmath>
#include <map>
#include <numbers>

#include "aspace/acquisition/ForwardKinematics.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/TextParsing.h"

namespace aspace::acquisition {
namespace {

using Dof = AsfSkeleton::Dof;

/// ASF tokens of one line: '#' starts a comment; commas and parentheses count as whitespace.
std::vector<std::string> tokensOf(std::string_view line) {
  std::string cleaned(line.substr(0, line.find('#')));
  for (char& c : cleaned)
    if (c == ',' || c == '(' || c == ')') c = ' ';
  std::vector<std::string> out;
  for (auto t : splitWhitespace(cleaned)) out.emplace_back(t);
  return out;
}

bool dofOf(std::string_view token, Dof& dof) {
  static const std::pair<const char*, Dof> kNames[] = {{"rx", Dof::RX}, {"ry", Dof::RY}, {"rz", Dof::RZ},
                                                       {"tx", Dof::TX}, {"ty", Dof::TY}, {"tz", Dof::TZ},
                                                       {"l", Dof::L}};
  for (const auto& [name, value] : kNames)
    if (equalsIgnoreCase(token, name)) {
      dof = value;
      return true;
    }
  return false;
}

/// Axis index of each letter of an Euler order token such as "XYZ", or fails.
std::array<int, 3> eulerOrder(const TextLines& lines, std::size_t i, std::string_view token) {
  std::array<int, 3> order{};
  bool seen[3] = {false, false, false};
  if (token.size() != 3) lines.fail(i, "expected an axis order such as XYZ, found " + quoted(token));
  for (int k = 0; k < 3; ++k) {
    const char c = static_cast<char>(std::tolower(static_cast<unsigned char>(token[k])));
    if (c < 'x' || c > 'z' || seen[c - 'x']) lines.fail(i, "expected an axis order such as XYZ, found " + quoted(token));
    order[k] = c - 'x';
    seen[c - 'x'] = true;
  }
  return order;
}

/// Axis matrix from x, y, z angles applied in `order` (first letter first).
Eigen::Matrix3d axisMatrix(const Eigen::Vector3d& xyzRadians, const std::array<int, 3>& order) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (int axis : order) r = elementaryRotation(axis, xyzRadians[axis]) * r;
  return r;
}

struct PendingBone {
  AsfSkeleton::Bone bone;
  std::size_t line = 0;
  bool hasDirection = false, hasLength = false;
  Eigen::Vector3d axisAngles = Eigen::Vector3d::Zero();
  std::array<int, 3> axisOrder{0, 1, 2};
};

}  // namespace

AsfSkeleton AsfSkeleton::read(const std::string& path) { return parse(readTextFile(path), path); }

int AsfSkeleton::indexOf(std::string_view name) const {
  for (std::size_t i = 0; i < bones_.size(); ++i)
    if (bones_[i].name == name) return static_cast<int>(i);
  return -1;
}

AsfSkeleton AsfSkeleton::parse(std::string_view text, const std::string& name) {
  const TextLines lines(text, name);
  AsfSkeleton s;
  s.file_ = name;
  if (trim(text).empty()) lines.failFile("empty file; expected an ASF skeleton (:version, :root, :bonedata)");

  enum class Section { None, Units, Documentation, Root, BoneData, Hierarchy, Other } section = Section::None;
  bool sawRoot = false, sawBoneData = false, sawHierarchy = false, inBone = false, inHierarchy = false;
  Eigen::Vector3d rootOrientation = Eigen::Vector3d::Zero();
  std::array<int, 3> rootAxisOrder{0, 1, 2};
  std::vector<PendingBone> pending;
  std::map<std::string, std::size_t> byName;
  std::vector<std::pair<std::size_t, std::vector<std::string>>> hierarchyLines;

  auto numbers = [&](std::size_t i, const std::vector<std::string>& t, std::size_t count, std::string_view what) {
    if (t.size() < count + 1)
      lines.fail(i, "expected " + std::to_string(count) + " values after " + std::string(what) + ", found " +
                        std::to_string(t.size() - 1));
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < count && k < 3; ++k) v[k] = lines.toDouble(i, t[k + 1], what);
    return v;
  };

  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto t = tokensOf(lines.line(i));
    if (t.empty()) continue;
    if (t[0][0] == ':') {
      if (inBone) lines.fail(i, "expected 'end' closing the bone begun on line " +
                                    std::to_string(lines.lineNumber(pending.back().line)) + ", found " + quoted(t[0]));
      const std::string& key = t[0];
      if (key == ":units") section = Section::Units;
      else if (key == ":documentation") section = Section::Documentation;
      else if (key == ":root") section = Section::Root, sawRoot = true;
      else if (key == ":bonedata") section = Section::BoneData, sawBoneData = true;
      else if (key == ":hierarchy") section = Section::Hierarchy, sawHierarchy = true;
      else if (key == ":version" || key == ":name") section = Section::None;
      else section = Section::Other;
      continue;
    }
    switch (section) {
      case Section::Units:
        if (t[0] == "length") {
          s.length_multiplier_ = numbers(i, t, 1, "length")[0];
          if (!(s.length_multiplier_ > 0.0)) lines.fail(i, "expected a positive length multiplier, found " + quoted(t[1]));
        } else if (t[0] == "angle") {
          if (t.size() < 2 || !(equalsIgnoreCase(t[1], "deg") || equalsIgnoreCase(t[1], "rad")))
            lines.fail(i, "expected angle deg or rad, found " + quoted(lines.line(i)));
          s.degrees_ = equalsIgnoreCase(t[1], "deg");
        } else if (t[0] == "mass") {
          numbers(i, t, 1, "mass");
        }
        break;
      case Section::Root:
        if (t[0] == "order") {
          for (std::size_t k = 1; k < t.size(); ++k) {
            Dof d;
            if (!dofOf(t[k], d)) lines.fail(i, "expected root order tokens TX TY TZ RX RY RZ, found " + quoted(t[k]));
            s.root_.order.push_back(d);
          }
        } else if (t[0] == "axis") {
          if (t.size() < 2) lines.fail(i, "expected an axis order after axis");
          rootAxisOrder = eulerOrder(lines, i, t[1]);
        } else if (t[0] == "position") {
          s.root_.position = numbers(i, t, 3, "position");
        } else if (t[0] == "orientation") {
          rootOrientation = numbers(i, t, 3, "orientation");
        }
        break;
      case Section::BoneData: {
        if (t[0] == "begin") {
          if (inBone) lines.fail(i, "expected 'end' before a new 'begin'");
          inBone = true;
          pending.emplace_back();
          pending.back().line = i;
          break;
        }
        if (!inBone) lines.fail(i, "expected 'begin' of a bone, found " + quoted(t[0]));
        PendingBone& p = pending.back();
        if (t[0] == "end") {
          inBone = false;
          if (p.bone.name.empty()) lines.fail(p.line, "bone has no name");
          if (!p.hasDirection || !p.hasLength)
            lines.fail(p.line, "bone " + p.bone.name + ": expected direction and length");
          const double norm = p.bone.direction.norm();
          if (norm > 0.0) p.bone.direction /= norm;
          else if (p.bone.length != 0.0) lines.fail(p.line, "bone " + p.bone.name + ": zero direction with non-zero length");
          const double toRadians = s.degrees_ ? std::numbers::pi / 180.0 : 1.0;
          p.bone.axis = axisMatrix(p.axisAngles * toRadians, p.axisOrder);
          if (!byName.emplace(p.bone.name, pending.size() - 1).second)
            lines.fail(p.line, "bone " + p.bone.name + " defined twice");
          if (p.bone.name == "root") lines.fail(p.line, "a bone may not be named root");
        } else if (t[0] == "name") {
          if (t.size() < 2) lines.fail(i, "expected a bone name after name");
          p.bone.name = t[1];
        } else if (t[0] == "direction") {
          p.bone.direction = numbers(i, t, 3, "direction");
          p.hasDirection = true;
        } else if (t[0] == "length") {
          p.bone.length = numbers(i, t, 1, "length")[0];
          if (p.bone.length < 0.0) lines.fail(i, "expected a non-negative bone length, found " + quoted(t[1]));
          p.hasLength = true;
        } else if (t[0] == "axis") {
          p.axisAngles = numbers(i, t, 3, "axis");
          if (t.size() < 5) lines.fail(i, "expected an axis order such as XYZ after the three axis angles");
          p.axisOrder = eulerOrder(lines, i, t[4]);
        } else if (t[0] == "dof") {
          for (std::size_t k = 1; k < t.size(); ++k) {
            Dof d;
            if (!dofOf(t[k], d)) lines.fail(i, "expected dof tokens rx ry rz tx ty tz l, found " + quoted(t[k]));
            p.bone.dofs.push_back(d);
          }
        }
        // id, limits (and their continuation lines), bodymass, cofmass: not needed for kinematics.
        break;
      }
      case Section::Hierarchy:
        if (t[0] == "begin") inHierarchy = true;
        else if (t[0] == "end") inHierarchy = false;
        else if (!inHierarchy) lines.fail(i, "expected 'begin' of the hierarchy, found " + quoted(t[0]));
        else hierarchyLines.emplace_back(i, t);
        break;
      default:
        break;
    }
  }
  if (inBone) lines.failFile("truncated: bone begun on line " + std::to_string(lines.lineNumber(pending.back().line)) +
                             " has no 'end'");
  if (!sawRoot || !sawBoneData) lines.failFile("expected :root and :bonedata sections, found " +
                                               std::string(sawRoot ? ":root only" : sawBoneData ? ":bonedata only" : "neither"));
  if (s.root_.order.empty()) lines.failFile("expected a root 'order' line, found none");
  const double toRadians = s.degrees_ ? std::numbers::pi / 180.0 : 1.0;
  s.root_.axis = axisMatrix(rootOrientation * toRadians, rootAxisOrder);
  if (!pending.empty() && !sawHierarchy) lines.failFile("expected a :hierarchy section for " +
                                                        std::to_string(pending.size()) + " bones, found none");

  // Parents from the hierarchy, then a breadth-first order from the root (parents first).
  std::vector<int> parentOf(pending.size(), -2);  // -2: not attached yet; -1: root
  std::vector<std::vector<std::size_t>> children(pending.size() + 1);  // last slot: root
  for (const auto& [i, t] : hierarchyLines) {
    std::size_t parentSlot = pending.size();
    int parentIndex = -1;
    if (t[0] != "root") {
      auto it = byName.find(t[0]);
      if (it == byName.end()) lines.fail(i, "hierarchy names bone " + quoted(t[0]) + " that :bonedata does not define");
      parentSlot = it->second;
      parentIndex = static_cast<int>(it->second);
    }
    for (std::size_t k = 1; k < t.size(); ++k) {
      auto it = byName.find(t[k]);
      if (it == byName.end()) lines.fail(i, "hierarchy names bone " + quoted(t[k]) + " that :bonedata does not define");
      if (parentOf[it->second] != -2) lines.fail(i, "bone " + t[k] + " is given a second parent");
      parentOf[it->second] = parentIndex;
      children[parentSlot].push_back(it->second);
    }
  }
  std::vector<std::size_t> order;
  std::vector<int> newIndex(pending.size(), -1);
  std::vector<std::size_t> queue = children[pending.size()];
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::size_t b = queue[q];
    newIndex[b] = static_cast<int>(order.size());
    order.push_back(b);
    for (std::size_t c : children[b]) queue.push_back(c);
  }
  for (std::size_t b = 0; b < pending.size(); ++b)
    if (newIndex[b] < 0)
      lines.fail(pending[b].line, "bone " + pending[b].bone.name + " is not reachable from root in the :hierarchy");
  for (std::size_t b : order) {
    Bone bone = std::move(pending[b].bone);
    bone.parent = parentOf[b] < 0 ? -1 : newIndex[parentOf[b]];
    s.bones_.push_back(std::move(bone));
  }
  return s;
}

}  // namespace aspace::acquisition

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

// The ASF's sections read line by line into bones in file order, then ordered parents first.
class AsfParser {
 public:
  explicit AsfParser(const TextLines& lines) : lines_(lines) {}

  void readLines() {
    for (std::size_t i = 0; i < lines_.size(); ++i) {
      const auto t = tokensOf(lines_.line(i));
      if (t.empty()) continue;
      if (t[0][0] == ':') keyword(i, t[0]);
      else if (section_ == Section::Units) unitsLine(i, t);
      else if (section_ == Section::Root) rootLine(i, t);
      else if (section_ == Section::BoneData) boneLine(i, t);
      else if (section_ == Section::Hierarchy) hierarchyLine(i, t);
    }
    checkComplete();
  }

  /// Bones parents first (breadth-first from the root), with parent indices into that order.
  std::vector<AsfSkeleton::Bone> orderedBones() {
    std::vector<int> parentOf(pending_.size(), -2);  // -2: not attached yet; -1: root
    std::vector<std::vector<std::size_t>> children(pending_.size() + 1);  // last slot: root
    for (const auto& [i, t] : hierarchyLines_) attachChildren(i, t, parentOf, children);
    std::vector<std::size_t> order;
    std::vector<int> newIndex(pending_.size(), -1);
    std::vector<std::size_t> queue = children[pending_.size()];
    for (std::size_t q = 0; q < queue.size(); ++q) {
      const std::size_t b = queue[q];
      newIndex[b] = static_cast<int>(order.size());
      order.push_back(b);
      for (std::size_t c : children[b]) queue.push_back(c);
    }
    for (std::size_t b = 0; b < pending_.size(); ++b)
      if (newIndex[b] < 0)
        lines_.fail(pending_[b].line, "bone " + pending_[b].bone.name + " is not reachable from root in the :hierarchy");
    std::vector<AsfSkeleton::Bone> bones;
    for (std::size_t b : order) {
      AsfSkeleton::Bone bone = std::move(pending_[b].bone);
      bone.parent = parentOf[b] < 0 ? -1 : newIndex[parentOf[b]];
      bones.push_back(std::move(bone));
    }
    return bones;
  }

  AsfSkeleton::Root root;
  double lengthMultiplier = 1.0;
  bool degrees = true;

 private:
  enum class Section { None, Units, Documentation, Root, BoneData, Hierarchy, Other };

  double toRadians() const { return degrees ? std::numbers::pi / 180.0 : 1.0; }

  Eigen::Vector3d numbers(std::size_t i, const std::vector<std::string>& t, std::size_t count, std::string_view what) const {
    if (t.size() < count + 1)
      lines_.fail(i, "expected " + std::to_string(count) + " values after " + std::string(what) + ", found " +
                         std::to_string(t.size() - 1));
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < count && k < 3; ++k) v[k] = lines_.toDouble(i, t[k + 1], what);
    return v;
  }

  std::vector<Dof> dofs(std::size_t i, const std::vector<std::string>& t, const char* expected) const {
    std::vector<Dof> out;
    for (std::size_t k = 1; k < t.size(); ++k) {
      Dof d;
      if (!dofOf(t[k], d)) lines_.fail(i, std::string("expected ") + expected + ", found " + quoted(t[k]));
      out.push_back(d);
    }
    return out;
  }

  void keyword(std::size_t i, const std::string& key) {
    if (inBone_) lines_.fail(i, "expected 'end' closing the bone begun on line " +
                                    std::to_string(lines_.lineNumber(pending_.back().line)) + ", found " + quoted(key));
    if (key == ":units") section_ = Section::Units;
    else if (key == ":documentation") section_ = Section::Documentation;
    else if (key == ":root") section_ = Section::Root, sawRoot_ = true;
    else if (key == ":bonedata") section_ = Section::BoneData, sawBoneData_ = true;
    else if (key == ":hierarchy") section_ = Section::Hierarchy, sawHierarchy_ = true;
    else if (key == ":version" || key == ":name") section_ = Section::None;
    else section_ = Section::Other;
  }

  void unitsLine(std::size_t i, const std::vector<std::string>& t) {
    if (t[0] == "length") {
      lengthMultiplier = numbers(i, t, 1, "length")[0];
      if (!(lengthMultiplier > 0.0)) lines_.fail(i, "expected a positive length multiplier, found " + quoted(t[1]));
    } else if (t[0] == "angle") {
      if (t.size() < 2 || !(equalsIgnoreCase(t[1], "deg") || equalsIgnoreCase(t[1], "rad")))
        lines_.fail(i, "expected angle deg or rad, found " + quoted(lines_.line(i)));
      degrees = equalsIgnoreCase(t[1], "deg");
    } else if (t[0] == "mass") {
      numbers(i, t, 1, "mass");
    }
  }

  void rootLine(std::size_t i, const std::vector<std::string>& t) {
    if (t[0] == "order") {
      const auto more = dofs(i, t, "root order tokens TX TY TZ RX RY RZ");
      root.order.insert(root.order.end(), more.begin(), more.end());
    } else if (t[0] == "axis") {
      if (t.size() < 2) lines_.fail(i, "expected an axis order after axis");
      rootAxisOrder_ = eulerOrder(lines_, i, t[1]);
    } else if (t[0] == "position") {
      root.position = numbers(i, t, 3, "position");
    } else if (t[0] == "orientation") {
      rootOrientation_ = numbers(i, t, 3, "orientation");
    }
  }

  void boneLine(std::size_t i, const std::vector<std::string>& t) {
    if (t[0] == "begin") {
      if (inBone_) lines_.fail(i, "expected 'end' before a new 'begin'");
      inBone_ = true;
      pending_.emplace_back();
      pending_.back().line = i;
      return;
    }
    if (!inBone_) lines_.fail(i, "expected 'begin' of a bone, found " + quoted(t[0]));
    PendingBone& p = pending_.back();
    if (t[0] == "end") {
      endBone(p);
    } else if (t[0] == "name") {
      if (t.size() < 2) lines_.fail(i, "expected a bone name after name");
      p.bone.name = t[1];
    } else if (t[0] == "direction") {
      p.bone.direction = numbers(i, t, 3, "direction");
      p.hasDirection = true;
    } else if (t[0] == "length") {
      p.bone.length = numbers(i, t, 1, "length")[0];
      if (p.bone.length < 0.0) lines_.fail(i, "expected a non-negative bone length, found " + quoted(t[1]));
      p.hasLength = true;
    } else if (t[0] == "axis") {
      p.axisAngles = numbers(i, t, 3, "axis");
      if (t.size() < 5) lines_.fail(i, "expected an axis order such as XYZ after the three axis angles");
      p.axisOrder = eulerOrder(lines_, i, t[4]);
    } else if (t[0] == "dof") {
      const auto more = dofs(i, t, "dof tokens rx ry rz tx ty tz l");
      p.bone.dofs.insert(p.bone.dofs.end(), more.begin(), more.end());
    }
    // id, limits (and their continuation lines), bodymass, cofmass: not needed for kinematics.
  }

  void endBone(PendingBone& p) {
    inBone_ = false;
    if (p.bone.name.empty()) lines_.fail(p.line, "bone has no name");
    if (!p.hasDirection || !p.hasLength) lines_.fail(p.line, "bone " + p.bone.name + ": expected direction and length");
    const double norm = p.bone.direction.norm();
    if (norm > 0.0) p.bone.direction /= norm;
    else if (p.bone.length != 0.0) lines_.fail(p.line, "bone " + p.bone.name + ": zero direction with non-zero length");
    p.bone.axis = axisMatrix(p.axisAngles * toRadians(), p.axisOrder);
    if (!byName_.emplace(p.bone.name, pending_.size() - 1).second) lines_.fail(p.line, "bone " + p.bone.name + " defined twice");
    if (p.bone.name == "root") lines_.fail(p.line, "a bone may not be named root");
  }

  void hierarchyLine(std::size_t i, const std::vector<std::string>& t) {
    if (t[0] == "begin") inHierarchy_ = true;
    else if (t[0] == "end") inHierarchy_ = false;
    else if (!inHierarchy_) lines_.fail(i, "expected 'begin' of the hierarchy, found " + quoted(t[0]));
    else hierarchyLines_.emplace_back(i, t);
  }

  void checkComplete() {
    if (inBone_) lines_.failFile("truncated: bone begun on line " + std::to_string(lines_.lineNumber(pending_.back().line)) +
                                 " has no 'end'");
    if (!sawRoot_ || !sawBoneData_)
      lines_.failFile("expected :root and :bonedata sections, found " +
                      std::string(sawRoot_ ? ":root only" : sawBoneData_ ? ":bonedata only" : "neither"));
    if (root.order.empty()) lines_.failFile("expected a root 'order' line, found none");
    root.axis = axisMatrix(rootOrientation_ * toRadians(), rootAxisOrder_);
    if (!pending_.empty() && !sawHierarchy_)
      lines_.failFile("expected a :hierarchy section for " + std::to_string(pending_.size()) + " bones, found none");
  }

  std::size_t boneNamed(std::size_t i, const std::string& name) const {
    auto it = byName_.find(name);
    if (it == byName_.end()) lines_.fail(i, "hierarchy names bone " + quoted(name) + " that :bonedata does not define");
    return it->second;
  }

  // One hierarchy line: a parent (or root) and its children.
  void attachChildren(std::size_t i, const std::vector<std::string>& t, std::vector<int>& parentOf,
                      std::vector<std::vector<std::size_t>>& children) const {
    std::size_t parentSlot = pending_.size();
    int parentIndex = -1;
    if (t[0] != "root") {
      parentSlot = boneNamed(i, t[0]);
      parentIndex = static_cast<int>(parentSlot);
    }
    for (std::size_t k = 1; k < t.size(); ++k) {
      const std::size_t child = boneNamed(i, t[k]);
      if (parentOf[child] != -2) lines_.fail(i, "bone " + t[k] + " is given a second parent");
      parentOf[child] = parentIndex;
      children[parentSlot].push_back(child);
    }
  }

  const TextLines& lines_;
  Section section_ = Section::None;
  bool sawRoot_ = false, sawBoneData_ = false, sawHierarchy_ = false, inBone_ = false, inHierarchy_ = false;
  Eigen::Vector3d rootOrientation_ = Eigen::Vector3d::Zero();
  std::array<int, 3> rootAxisOrder_{0, 1, 2};
  std::vector<PendingBone> pending_;
  std::map<std::string, std::size_t> byName_;
  std::vector<std::pair<std::size_t, std::vector<std::string>>> hierarchyLines_;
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
  AsfParser parser(lines);
  parser.readLines();
  s.length_multiplier_ = parser.lengthMultiplier;
  s.degrees_ = parser.degrees;
  s.bones_ = parser.orderedBones();
  s.root_ = std::move(parser.root);
  return s;
}

}  // namespace aspace::acquisition

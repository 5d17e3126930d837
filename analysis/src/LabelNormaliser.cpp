#include "aspace/analysis/LabelNormaliser.h"

#include <algorithm>
#include <cctype>
#include <unordered_map>

namespace aspace::analysis {

namespace {

struct Landmark {
  std::string_view code;
  std::string_view words;
  std::initializer_list<std::string_view> terms;  ///< body terms (lower case, no separators)
};

// One row per landmark: the code, plain words, and the spellings of the protocols we know (the
// side removed). Plug-in Gait / Helen Hayes / Cortex (LASI, L.ASIS, V.Sacral), CAST (LASIS, LE, ME,
// LM, MM, CA, GT), Qualisys and ISB (L_IAS, L_FLE, L_FAL, L_FCC, CV7, SNJ, SXS, L_SAJ, L_HLE,
// L_RSP, L_UHE, L_HDF), Xsens MVN (pLeftASI, pLeftKneeLatEpicondyle, ...), Motive baseline
// (WaistLFront, LKneeOut, BackTop, HeadTop), Vicon Blade (LFWT, LBWT), OpenSim gait models
// (R.Knee.Lat, RLFC, RMMAL, LCAL, LKJC), BTS (r mall, r knee), CGM2 (LMED).
const Landmark kLandmarks[] = {
    {"ASI", "anterior superior iliac spine",
     {"asi", "asis", "ias", "fwt", "waistfront", "frontwaist", "antsupiliacspine", "iliacantsup"}},
    {"PSI", "posterior superior iliac spine", {"psi", "psis", "ips", "bwt", "waistback", "backwaist"}},
    {"SAC", "sacrum", {"sacr", "sacrum", "sacral", "vsacral", "vsac", "sac", "s2"}},
    {"HIP", "hip marker", {"hip"}},
    {"HJC", "hip joint centre", {"hjc", "hipjointcentre", "hipjointcenter", "hipcentre", "hipcenter"}},
    {"GTR", "greater trochanter", {"gtr", "gt", "ftc", "greatertrochanter", "trochanter", "troch"}},
    {"KNE", "lateral knee",
     {"kne", "knee", "kn", "fle", "lfc", "le", "kneelat", "kneelateral", "latknee", "kneeout",
      "kneelatepicondyle", "latfemepicondyle", "knjntln"}},
    {"KNM", "medial knee",
     {"knm", "kneem", "knem", "knein", "kneemed", "kneemedial", "medknee", "fme", "mfc", "me",
      "kneemedepicondyle", "medfemepicondyle"}},
    {"KJC", "knee joint centre", {"kjc", "kneejointcentre", "kneejointcenter", "kneecentre", "kneecenter"}},
    {"ANK", "lateral malleolus",
     {"ank", "ankle", "mall", "lmal", "lmall", "fal", "lm", "latmalleolus", "anklelat", "anklelateral", "ankleout",
      "latmal", "malleoluslat"}},
    {"ANM", "medial malleolus",
     {"anm", "ankm", "ankin", "ankmed", "anklemed", "anklemedial", "anklein", "tam", "mmal", "mmall", "mm", "med",
      "medmalleolus", "medmal", "malleolusmed"}},
    {"AJC", "ankle joint centre", {"ajc", "anklejointcentre", "anklejointcenter", "anklecentre", "anklecenter"}},
    {"HEE", "heel", {"hee", "heel", "cal", "calc", "fcc", "ca", "heelfoot", "calcaneus"}},
    {"C7", "7th cervical vertebra", {"c7", "cv7", "vc7", "c7spinalprocess", "backtop"}},
    {"CLAV", "jugular notch", {"clav", "ij", "snj", "jugularnotch", "sternalnotch", "incisurajugularis"}},
    {"STRN", "xiphoid process / sternum", {"strn", "px", "sxs", "xiphoid", "xyphoid", "sternum", "chest"}},
    {"T8", "8th thoracic vertebra", {"t8", "tv8", "t8spinalprocess"}},
    {"T10", "10th thoracic vertebra", {"t10", "tv10", "t10spinalprocess"}},
    {"T12", "12th thoracic vertebra", {"t12", "th12", "tv12", "t12spinalprocess"}},
    {"SHO", "acromion (shoulder)",
     {"sho", "shoulder", "should", "acromion", "acromium", "saj", "acr", "shouldertop", "acromioclavicular"}},
    {"ELB", "lateral elbow", {"elb", "elbow", "hle", "armlatepicondyle", "elbowout", "elbowlat", "elbowlateral"}},
    {"ELM", "medial elbow", {"elm", "elbm", "hme", "armmedepicondyle", "elbowin", "elbowmed", "elbowmedial"}},
    {"WRA", "radial styloid (wrist)",
     {"wra", "rsp", "radialstyloid", "radstyloid", "wristlat", "wristlateral", "wristout"}},
    {"WRB", "ulnar styloid (wrist)",
     {"wrb", "uhe", "usp", "ulnarstyloid", "ulnstyloid", "wristmed", "wristmedial", "wristin"}},
    {"WRI", "wrist", {"wri", "wrist", "wjc"}},
    {"FHD", "front of the head", {"fhd", "hdf", "headfront", "fronthead", "fhea", "frontofhead"}},
    {"BHD", "back of the head", {"bhd", "hdb", "headback", "backhead", "rearhead", "rhea", "backofhead"}},
    {"HDT", "top of the head", {"hdt", "tophead", "topofhead", "headtop", "thea", "vertex"}},
    {"TMP", "temple", {"temple", "tmp"}},
    {"EAR", "ear", {"auricularis", "ear", "tragus"}},
};

const std::unordered_map<std::string_view, const Landmark*>& termTable() {
  static const auto table = [] {
    std::unordered_map<std::string_view, const Landmark*> t;
    for (const Landmark& l : kLandmarks)
      for (std::string_view term : l.terms) t.emplace(term, &l);
    return t;
  }();
  return table;
}

char lowerChar(char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); }
bool isUpper(char c) { return std::isupper(static_cast<unsigned char>(c)) != 0; }
bool isLower(char c) { return std::islower(static_cast<unsigned char>(c)) != 0; }
bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }
bool isAlnum(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0; }

std::string lowerOf(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = lowerChar(c);
  return out;
}

// Words of a label: runs of letters and digits, split where a lower-case letter or a digit is
// followed by a capital (camelCase: "pLeftKneeLatEpicondyle", "LShoulderTop", "pC7SpinalProcess").
std::vector<std::string> wordsOf(std::string_view s) {
  std::vector<std::string> words;
  std::string cur;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (!isAlnum(c)) {
      if (!cur.empty()) words.push_back(std::move(cur)), cur.clear();
      continue;
    }
    if (!cur.empty() && isUpper(c) && (isLower(cur.back()) || isDigit(cur.back()))) words.push_back(std::move(cur)), cur.clear();
    cur.push_back(c);
  }
  if (!cur.empty()) words.push_back(std::move(cur));
  return words;
}

char sideWord(std::string_view w) {
  const std::string l = lowerOf(w);
  if (l == "l" || l == "left") return 'L';
  if (l == "r" || l == "right") return 'R';
  return 0;
}

std::string joined(const std::vector<std::string>& words, std::size_t from = 0) {
  std::string out;
  for (std::size_t i = from; i < words.size(); ++i) out += lowerOf(words[i]);
  return out;
}

}  // namespace

std::string LabelParts::key() const {
  std::string k;
  if (side) k.push_back(side);
  k.push_back(':');
  k += landmark.empty() ? body : landmark;
  return k;
}

std::string_view LabelNormaliser::subject(std::string_view label) {
  const std::size_t colon = label.rfind(':');
  return colon == std::string_view::npos ? std::string_view() : label.substr(0, colon);
}

std::string LabelNormaliser::literal(std::string_view label) {
  const std::size_t colon = label.rfind(':');
  if (colon != std::string_view::npos) label.remove_prefix(colon + 1);
  std::string out;
  out.reserve(label.size());
  for (char c : label) {
    if (c == ' ' || c == '.' || c == '_' || c == '-' || c == '\0' || c == '\t') continue;
    out.push_back(lowerChar(c));
  }
  return out;
}

std::string_view LabelNormaliser::landmarkOf(std::string_view body) {
  const auto& t = termTable();
  const auto it = t.find(body);
  return it == t.end() ? std::string_view() : it->second->code;
}

std::string_view LabelNormaliser::describe(std::string_view code) {
  for (const Landmark& l : kLandmarks)
    if (l.code == code) return l.words;
  return {};
}

LabelParts LabelNormaliser::parse(std::string_view label) {
  LabelParts p;
  const std::size_t colon = label.rfind(':');
  if (colon != std::string_view::npos) {
    p.subject = std::string(label.substr(0, colon));
    label.remove_prefix(colon + 1);
  }
  // Trim spaces and NULs (C3D labels are padded).
  while (!label.empty() && (label.back() == ' ' || label.back() == '\0')) label.remove_suffix(1);
  while (!label.empty() && label.front() == ' ') label.remove_prefix(1);
  p.name = std::string(label);
  std::vector<std::string> words = wordsOf(label);
  // Prefixes that name the rig, not the landmark: Xsens "p" (pLeftASI), 3ds Max Biped "Bip01".
  if (words.size() > 1) {
    const std::string first = lowerOf(words[0]);
    const bool biped = first.size() >= 3 && first.starts_with("bip") &&
                       std::all_of(first.begin() + 3, first.end(), [](char c) { return isDigit(c); });
    if (first == "p" || biped) words.erase(words.begin());
  }
  // Side: a word of its own (L, R, Left, Right) ...
  if (words.size() > 1)
    for (std::size_t i = 0; i < words.size() && !p.side; ++i)
      if (const char s = sideWord(words[i])) {
        p.side = s;
        words.erase(words.begin() + static_cast<std::ptrdiff_t>(i));
      }
  // ... a capital L/R glued to a capitalised word (LShoulderTop, WaistLFront) ...
  if (!p.side)
    for (auto& w : words)
      if (w.size() >= 3 && (w[0] == 'L' || w[0] == 'R') && isUpper(w[1]) && isLower(w[2])) {
        p.side = w[0];
        w.erase(0, 1);
        break;
      }
  // ... or a leading l/r/left/right when what follows is a landmark we know (LASI, l_asis, rknee,
  // leftknee). Never otherwise: "lowerback", "root", "RHEA" (rear head) keep their first letter.
  if (!p.side && !words.empty()) {
    const std::string first = lowerOf(words[0]);
    const std::string rest = joined(words, 1);
    for (std::string_view prefix : {"left", "right", "l", "r"}) {
      if (first.size() <= prefix.size() || !first.starts_with(prefix)) continue;
      const std::string remainder = first.substr(prefix.size()) + rest;
      if (landmarkOf(remainder).empty()) continue;
      p.side = prefix[0] == 'l' ? 'L' : 'R';
      words[0].erase(0, prefix.size());
      break;
    }
  }
  p.body = joined(words);
  p.landmark = std::string(landmarkOf(p.body));
  return p;
}

std::string LabelNormaliser::canonical(std::string_view label) { return parse(label).key(); }

std::vector<std::string> LabelNormaliser::subjects(const std::vector<std::string>& labels) {
  std::vector<std::string> out;
  for (const auto& l : labels) {
    const std::string_view s = subject(l);
    if (s.empty()) continue;
    if (std::find(out.begin(), out.end(), s) == out.end()) out.emplace_back(s);
  }
  return out;
}

}  // namespace aspace::analysis

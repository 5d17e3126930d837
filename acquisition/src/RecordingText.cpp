#include "aspace/acquisition/RecordingText.h"

#include <set>

#include "aspace/base/Utf8.h"

namespace aspace::acquisition {

std::size_t replaceInvalidUtf8(Recording& recording) {
  std::size_t changed = 0;
  std::string first;  // the first changed string, as it reads now, for the warning
  auto fix = [&](std::string& s) {
    if (base::Utf8::replaceInvalid(s) == 0) return false;
    if (changed++ == 0) first = s;
    return true;
  };
  bool labels_changed = false;
  for (std::string& l : recording.markers.labels) labels_changed |= fix(l);
  if (labels_changed) {
    // Labels that differed only in their bad bytes must stay apart: the frame layout is by label.
    std::set<std::string> seen;
    for (std::string& l : recording.markers.labels) {
      if (seen.insert(l).second) continue;
      for (int k = 2;; ++k)
        if (seen.insert(l + "_" + std::to_string(k)).second) {
          l += "_" + std::to_string(k);
          break;
        }
    }
  }
  fix(recording.subject);
  fix(recording.manufacturer);
  fix(recording.units);
  for (RecordingEvent& e : recording.events) {
    fix(e.label);
    fix(e.context);
  }
  for (std::string& w : recording.warnings) base::Utf8::replaceInvalid(w);  // they quote the file's text
  if (changed > 0)
    recording.warnings.push_back(std::to_string(changed) + " label(s) or name(s) held bytes that are not UTF-8; " +
                                 "replaced by U+FFFD (first: \"" + first + "\")");
  return changed;
}

}  // namespace aspace::acquisition

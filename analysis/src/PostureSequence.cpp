#include "aspace/analysis/PostureSequence.h"

namespace aspace::analysis {

int PostureSequence::validCount() const {
  int n = 0;
  for (auto v : valid) n += v ? 1 : 0;
  return n;
}

}  // namespace aspace::analysis

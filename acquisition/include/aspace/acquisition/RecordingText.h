#pragma once
// RecordingText: the text a reader took from a file — marker labels, subject, manufacturer, units,
// event labels and contexts — made safe to pass on. Bytes that are not UTF-8 are replaced by U+FFFD
// and a warning names what was changed: a protobuf string must be UTF-8 (a SessionInfo holding
// anything else cannot be parsed by any receiver) and so must JSON. Every reader calls it last.
#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// Replaces ill-formed UTF-8 in every string of `recording` (labels renamed apart should two become
/// equal) and appends one warning saying how many strings were changed. Returns that count.
std::size_t replaceInvalidUtf8(Recording& recording);

}  // namespace aspace::acquisition

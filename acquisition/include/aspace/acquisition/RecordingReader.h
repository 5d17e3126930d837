#pragma once
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

struct ReadOptions {
  /// For AMC files: the skeleton to use; empty = the .asf of the same stem beside it
  /// (CMU naming: 07_06.amc -> 07.asf is also tried).
  std::string asf_path;
  /// The recording's frame rate in Hz when the file states none (AMC) or states it wrongly;
  /// 0 = the file's. A rate that overrides a stated one is reported in Recording::warnings.
  double rate_hz = 0.0;
  /// Several subjects in one file (labels "Name:LASI", "Other:LASI"): keep this one only; empty =
  /// all (readSubjects() gives one recording per subject).
  std::string subject;
};

/// Opens any supported recording, choosing the reader by content and extension, and applies
/// options.rate_hz. Throws ReadError naming the file and the problem.
Recording readRecording(const std::string& path, const ReadOptions& options = {});

/// readRecording(), then one recording per subject when the labels carry several subject prefixes
/// (splitSubjects), or only options.subject's. Throws ReadError when options.subject names no
/// subject of the file (the message lists those it has).
std::vector<Recording> readSubjects(const std::string& path, const ReadOptions& options = {});

}  // namespace aspace::acquisition

#pragma once
// Several subjects in one recording: Vicon Nexus writes each labelled subject's markers as
// "Subject:Label"; Motive streams "Asset:Label". splitSubjects() gives one Recording per subject
// prefix (labels, positions, missing flags and residuals of that subject's markers; events whose
// context names the subject or no one; Recording::subject set), so each walker is analysed,
// trained and tracked on its own.
#include <string>
#include <vector>

#include "aspace/acquisition/Recording.h"

namespace aspace::acquisition {

/// The distinct subject prefixes of the recording's labels, in order of first appearance.
std::vector<std::string> subjectsOf(const Recording& recording);

/// One recording per subject when there are two or more prefixes; the recording itself (one entry)
/// otherwise. Labels without a prefix (unlabelled "*12" points, model outputs) belong to no
/// subject and are left out of every part, with a warning saying how many.
std::vector<Recording> splitSubjects(const Recording& recording);

/// The part of `recording` for one subject (as splitSubjects would give it), or the recording itself
/// when it has no prefixes and subject is its own Recording::subject. Throws ReadError naming the
/// subjects the file holds when `subject` is not one of them.
Recording subjectPart(const Recording& recording, const std::string& subject);

}  // namespace aspace::acquisition

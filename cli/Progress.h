#pragma once
// cli — progress lines on stderr when it is a terminal (isatty), nothing otherwise, so logs
// and pipes stay clean.
#include <string>

#include "TrainingJob.h"

namespace aspace::cli {

/// A Progress printing "\r<command>: <stage> i/n item" on a terminal; an empty function otherwise.
Progress terminalProgress(const std::string& command);
/// Ends the progress line (newline) if one was printed.
void endProgress();

}  // namespace aspace::cli

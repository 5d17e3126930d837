#pragma once
// The `--usb` half of `aspace capture`: its options, kept here so CaptureCommand.cpp only adds a
// call and a branch. The capture loop itself is stream::runUsbCapture.
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "aspace/stream/UsbCapture.h"

namespace aspace::cli {

/// Adds --usb, --interface, --endpoint, --detach-kernel-driver, --wait, --transfers to `sub`.
void addUsbCaptureOptions(CLI::App& sub, stream::UsbCaptureOptions& usb);

/// Runs the USB capture with the options it shares with the file replayer. Throws
/// std::invalid_argument when FILEs are given too, or more than one --session.
int runUsbCaptureCommand(stream::UsbCaptureOptions usb, const std::vector<std::string>& files,
                         const std::vector<std::string>& sessions);

}  // namespace aspace::cli

#pragma once
// The `--usb` half of `aspace capture`: its options, kept here so CaptureCommand.cpp only adds a
// call and a branch. The source is acquisition::usb::UsbFrameSource, the loop stream::CaptureLoop.
#include <CLI/CLI.hpp>
#include <string>

#include "aspace/acquisition/usb/UsbFrameSource.h"

namespace aspace::cli {

struct UsbCaptureOptions {
  std::string device;  ///< VID:PID[:SERIAL]; empty = not a USB capture
  acquisition::usb::UsbSourceOptions source;
};

/// Adds --usb, --interface, --endpoint, --detach-kernel-driver, --wait, --transfers to `sub`.
void addUsbCaptureOptions(CLI::App& sub, UsbCaptureOptions& usb);

}  // namespace aspace::cli

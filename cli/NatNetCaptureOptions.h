#pragma once
// The `--natnet` half of `aspace capture`: its options, kept here so CaptureCommand.cpp only adds a
// call and a branch. The source is acquisition::natnet::NatNetFrameSource, the loop stream::CaptureLoop.
#include <CLI/CLI.hpp>
#include <string>

#include "aspace/acquisition/natnet/NatNetFrameSource.h"

namespace aspace::cli {

struct NatNetCaptureOptions {
  std::string server;     ///< HOST[:CMDPORT]; empty = not a NatNet capture
  std::string multicast;  ///< --multicast GROUP
  std::string local;      ///< --local IF (an address of the interface)
  std::string up_axis = "y";
  std::string version = "3.0";
  int receive_buffer = 4 << 20;

  /// The source options, parsed; throws std::invalid_argument naming the option.
  acquisition::natnet::NatNetSourceOptions sourceOptions() const;
};

/// Adds --natnet, --multicast, --local, --natnet-up-axis, --natnet-version, --receive-buffer to `sub`.
void addNatNetCaptureOptions(CLI::App& sub, NatNetCaptureOptions& natnet);

}  // namespace aspace::cli

#pragma once
// Exporter: one way of turning a recorded session file into files other tools read. `aspace
// export` offers every registered exporter as `--<name> OUT`; adding a format is writing one
// Exporter and adding it to the table in Exporter.cpp.
//
// Inputs: a SessionFile and which sessions to export. Outputs: files at the path given.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "aspace/replay/SessionFile.h"

namespace aspace::replay {

struct ExportRequest {
  std::string session;                ///< single-session formats: "" = the only one recorded
  std::vector<std::string> sessions;  ///< multi-session formats: empty = all
  /// Per-pass formats (C3D, TRC, MOT): this loop pass only, written to OUT; without it every
  /// recorded pass is written, to OUT itself when there is one, else OUT-passN.ext each.
  std::optional<std::uint32_t> pass;
};

class Exporter {
 public:
  virtual ~Exporter() = default;
  /// Option name without dashes ("c3d" -> --c3d).
  virtual std::string_view name() const = 0;
  /// What OUT is, for help: "FILE" or "DIR".
  virtual std::string_view target() const = 0;
  /// One line for `aspace export --help`.
  virtual std::string_view description() const = 0;
  /// Writes the export to `out`; returns a summary for the user (a line per file written). Throws
  /// std::invalid_argument (nothing to export, unknown session) or std::runtime_error (cannot
  /// write), naming the file.
  virtual std::string write(const SessionFile& file, const ExportRequest& request, const std::string& out) const = 0;
};

class ExporterRegistry {
 public:
  static std::span<const Exporter* const> all();
  /// The exporter called `name`, or null.
  static const Exporter* find(std::string_view name);
};

}  // namespace aspace::replay

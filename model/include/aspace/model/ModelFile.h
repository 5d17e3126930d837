#pragma once
// aspace::model — the action-model file (proto/aspace/model.proto): lossless save/load of an
// analysis::ActionModel. Layout: magic "ASPCMODL" (8 bytes), payload length (uint64, little
// endian), payload = serialized aspace.proto.ActionModelFile ending (since 1.4) with its CRC-32C.
// Loading checks, in order: magic (not a model file), length (truncated / trailing bytes), the
// checksum (damaged), protobuf parse, schema major version, every size against n and m, then the
// contents (finite values, eigenvalues >= 0 and > 0 for the m retained, descending, an orthonormal
// basis, key-frame phases in [0, 1)), so a corrupt file is an error naming the file and the field,
// never a crash or a wrong model. Files of 1.0-1.3 (no checksum) are read as before.
#include <cstdint>
#include <string>

#include "aspace/analysis/ActionModel.h"
#include "aspace/model/ModelFileError.h"

namespace aspace::model {

class ModelFile {
 public:
  static constexpr std::uint32_t kMajorVersion = 1;
  static constexpr std::uint32_t kMinorVersion = 7;
  /// Largest model file load() reads (real ones are well under 1 MB).
  static constexpr std::uint64_t kMaxFileBytes = 256ull << 20;
  static constexpr char kMagic[9] = "ASPCMODL";

  /// Writes atomically (temporary file then rename). Throws ModelFileError.
  static void save(const analysis::ActionModel& model, const std::string& path);
  /// Throws ModelFileError.
  static analysis::ActionModel load(const std::string& path);

  /// The file's bytes for a model.
  static std::string encode(const analysis::ActionModel& model);
  /// Model from a file's bytes; name is used in error messages.
  static analysis::ActionModel decode(const std::string& bytes, const std::string& name);
};

}  // namespace aspace::model

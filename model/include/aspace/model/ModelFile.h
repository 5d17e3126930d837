#pragma once
// aspace::model — the action-model file (proto/aspace/model.proto): lossless save/load of an
// analysis::ActionModel. Layout: magic "ASPCMODL" (8 bytes), payload length (uint64, little
// endian), payload = serialized aspace.proto.ActionModelFile. Loading checks, in order: magic
// (not a model file), length (truncated / trailing bytes), protobuf parse, schema major version,
// then every size against n and m, so a corrupt file is an error naming the file and the field,
// never a crash or a wrong model.
#include <cstdint>
#include <string>

#include "aspace/analysis/ActionModel.h"
#include "aspace/model/ModelFileError.h"

namespace aspace::model {

class ModelFile {
 public:
  static constexpr std::uint32_t kMajorVersion = 1;
  static constexpr std::uint32_t kMinorVersion = 4;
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

#pragma once
// The contracts as the binary carries them: the .proto files and protoc's Python modules, so
// `aspace proto --proto DIR / --python DIR` gives a client what it needs without protoc or a build
// tree. Generated at build time (cmake/EmbedFiles.cmake).
#include <string_view>
#include <vector>

namespace aspace::contracts {

struct ContractFile {
  std::string_view kind;   ///< "proto" or "python"
  std::string_view name;   ///< path under the output folder, e.g. "aspace/wire.proto"
  std::string_view bytes;
};

const std::vector<ContractFile>& files();

}  // namespace aspace::contracts

#pragma once
// WireSchema: the wire contract as data, for tools that decode it without protoc: the binary
// FileDescriptorSet of wire.proto and what it imports (what MCAP's protobuf profile stores as a
// schema, what `aspace proto --descriptor` writes, what protobufjs and Python's descriptor_pool
// load), and the full names of the four wire messages.
#include <string>
#include <string_view>

namespace aspace::stream {

struct WireSchema {
  /// Serialised google.protobuf.FileDescriptorSet: aspace/common.proto, then aspace/wire.proto
  /// (dependencies first, as protoc --include_imports writes them).
  static std::string descriptorSet();
  /// "aspace.proto.SessionInfo" etc. for a topic kind name ("session", "frames", "phase", "events");
  /// "" for anything else.
  static std::string_view messageName(std::string_view kind);
};

}  // namespace aspace::stream

#include "aspace/stream/WireSchema.h"

#include <google/protobuf/descriptor.h>
#include <google/protobuf/descriptor.pb.h>

#include <functional>
#include <set>

#include "aspace/wire.pb.h"

namespace aspace::stream {

std::string WireSchema::descriptorSet() {
  google::protobuf::FileDescriptorSet set;
  std::set<const google::protobuf::FileDescriptor*> added;
  const std::function<void(const google::protobuf::FileDescriptor*)> add = [&](const google::protobuf::FileDescriptor* f) {
    if (!added.insert(f).second) return;
    for (int i = 0; i < f->dependency_count(); ++i) add(f->dependency(i));
    f->CopyTo(set.add_file());
  };
  add(proto::PhaseEvent::descriptor()->file());
  return set.SerializeAsString();
}

std::string_view WireSchema::messageName(std::string_view kind) {
  if (kind == "session") return "aspace.proto.SessionInfo";
  if (kind == "frames") return "aspace.proto.MarkerFrame";
  if (kind == "phase") return "aspace.proto.PhaseState";
  if (kind == "events") return "aspace.proto.PhaseEvent";
  return {};
}

}  // namespace aspace::stream

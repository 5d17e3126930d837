// `aspace proto [--proto DIR] [--python DIR] [--descriptor FILE]`: the wire contract for clients in
// any language, from the binary itself: the .proto files (for protoc or protobufjs), protoc's Python
// modules (PYTHONPATH=DIR, then `from aspace import wire_pb2`), or the binary FileDescriptorSet of
// wire.proto with its imports (protobufjs Root.fromDescriptor, Python descriptor_pool). No protoc,
// no build tree needed.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "Command.h"
#include "ContractFiles.h"
#include "aspace/stream/WireSchema.h"

namespace aspace::cli {
namespace {

struct ProtoOptions {
  std::string proto_dir, python_dir, descriptor;
};

void writeFile(const std::filesystem::path& path, std::string_view bytes) {
  std::error_code ec;
  if (!path.parent_path().empty()) std::filesystem::create_directories(path.parent_path(), ec);
  if (ec) throw std::runtime_error(path.parent_path().string() + ": cannot create directory: " + ec.message());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

int runProto(const ProtoOptions& o) {
  for (const auto& f : contracts::files()) {
    const std::string& dir = f.kind == "proto" ? o.proto_dir : o.python_dir;
    if (dir.empty()) continue;
    const auto path = std::filesystem::path(dir) / std::string(f.name);
    writeFile(path, f.bytes);
    std::cerr << "proto: " << path.string() << "\n";
  }
  if (!o.descriptor.empty()) {
    writeFile(o.descriptor, stream::WireSchema::descriptorSet());
    std::cerr << "proto: " << o.descriptor << " (FileDescriptorSet of aspace/wire.proto and its imports)\n";
  }
  return 0;
}

std::function<int()> configureProto(CLI::App& sub) {
  auto o = std::make_shared<ProtoOptions>();
  auto* proto = sub.add_option("--proto", o->proto_dir, "Write the .proto files into DIR/aspace/")->type_name("DIR");
  auto* python = sub.add_option("--python", o->python_dir, "Write the Python modules into DIR/aspace/ (PYTHONPATH=DIR)")->type_name("DIR");
  auto* descriptor = sub.add_option("--descriptor", o->descriptor, "Write the wire contract as a binary FileDescriptorSet")
                         ->type_name("FILE");
  sub.callback([proto, python, descriptor] {
    if (proto->count() + python->count() + descriptor->count() == 0)
      throw CLI::ValidationError("give at least one of --proto, --python, --descriptor");
  });
  return [o] { return runProto(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(proto, "proto", "Write the wire contract for clients: .proto files, Python modules, descriptor set",
                        configureProto);

}  // namespace aspace::cli

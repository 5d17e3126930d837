#include "NatNetCaptureOptions.h"

#include <stdexcept>

namespace aspace::cli {

using namespace acquisition::natnet;

NatNetSourceOptions NatNetCaptureOptions::sourceOptions() const {
  NatNetSourceOptions o;
  try {
    o.server = Ipv4Endpoint::parse(server, Protocol::kCommandPort);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--natnet " + std::string(e.what()) + "; expected HOST[:CMDPORT], e.g. 192.168.0.106 or 127.0.0.1:1510");
  }
  if (!multicast.empty()) {
    Ipv4Endpoint group;
    try {
      group = Ipv4Endpoint::host(multicast);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--multicast " + std::string(e.what()));
    }
    if (!group.isMulticast())
      throw std::invalid_argument("--multicast '" + multicast + "': expected an IPv4 multicast group (224.0.0.0-239.255.255.255), e.g. 239.255.42.99");
  }
  if (!local.empty()) {
    try {
      (void)Ipv4Endpoint::host(local);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("--local " + std::string(e.what()) + "; expected the address of a local interface");
    }
  }
  o.multicast_group = multicast;
  o.local_interface = local;
  o.receive_buffer_bytes = receive_buffer;
  o.client.up_axis = up_axis == "none" ? "" : up_axis;
  try {
    o.client.version = Version::parse(version);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--natnet-version: " + std::string(e.what()));
  }
  return o;
}

void addNatNetCaptureOptions(CLI::App& sub, NatNetCaptureOptions& natnet) {
  sub.add_option("--natnet", natnet.server,
                 "Capture from an OptiTrack Motive (NatNet) server HOST[:CMDPORT] instead of FILEs (command port default 1510)");
  sub.add_option("--multicast", natnet.multicast, "--natnet: multicast group to join (default: the one the server names)");
  sub.add_option("--local", natnet.local, "--natnet: address of the local interface to use (default: any)");
  sub.add_option("--natnet-up-axis", natnet.up_axis, "--natnet: up axis Motive streams (x, y, z or none)")
      ->default_val("y")
      ->check(CLI::IsMember({"x", "y", "z", "none"}));
  sub.add_option("--natnet-version", natnet.version, "--natnet: NatNet version announced when connecting")->default_val("3.0");
  sub.add_option("--receive-buffer", natnet.receive_buffer, "--natnet: UDP receive buffer to ask the kernel for, bytes")
      ->default_val(4 << 20)
      ->check(CLI::Range(65536, 1 << 30));
}

}  // namespace aspace::cli

// `aspace natnet-serve FILE`: a NatNet server streaming a recording as OptiTrack Motive streams a
// live take (acquisition::natnet::NatNetServer), for trying `aspace capture --natnet` without a
// camera system, and for the tests and benchmarks. This file wires options to it.
#include <iostream>

#include "aspace/base/NetworkPort.h"

#include "Command.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/natnet/NatNetServer.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {
namespace {

using namespace acquisition::natnet;

struct ServeOptions {
  std::string file;
  std::string version = "3.0";
  std::string multicast;
  bool unicast = false;
  bool quiet = false;
  NatNetServerOptions server;
};

int runServe(ServeOptions& o) {
  stream::ShutdownSignal::install();
  if (o.unicast && !o.multicast.empty()) throw std::invalid_argument("natnet-serve: give --unicast or --multicast GROUP, not both");
  try {
    o.server.version = Version::parse(o.version);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--natnet-version: " + std::string(e.what()));
  }
  o.server.multicast = !o.unicast;
  if (!o.multicast.empty()) o.server.group = o.multicast;
  NatNetServer server(acquisition::readRecording(o.file), o.server);
  if (!o.quiet)
    std::cerr << "natnet-serve: " << o.file << " as skeleton '" << server.asset() << "' of " << server.labels().size()
              << " markers at " << server.rateHz() << " Hz, NatNet " << server.options().version.str()
              << ", commands on " << server.commandEndpoint().str() << ", frames "
              << (server.options().multicast ? "multicast to " + server.options().group + ":" + std::to_string(server.options().data_port)
                                             : std::string("unicast to each client"))
              << (o.server.loop ? ", looping" : "") << "\n";
  const NatNetServerCounters c = server.run([] { return stream::ShutdownSignal::requested(); });
  if (!o.quiet)
    std::cerr << "natnet-serve: " << (stream::ShutdownSignal::requested() ? "stopped by signal" : "finished") << ", "
              << c.frames_sent << " frames, " << c.connects << " connects, " << c.definitions_sent
              << " model definitions, " << c.requests << " requests, " << c.malformed << " malformed commands, "
              << c.send_failures << " send failures, max lateness " << c.max_late_ns / 1000 << " us\n";
  return 0;
}

std::function<int()> configureServe(CLI::App& sub) {
  auto o = std::make_shared<ServeOptions>();
  sub.add_option("file", o->file, "Recording to serve (C3D, TRC, AMC, BVH)")->required();
  sub.add_option("--local", o->server.local, "Address to serve on (commands, and the interface multicast leaves by)")
      ->default_val("127.0.0.1");
  sub.add_option("--command-port", o->server.command_port, "Command port (Motive: 1510)")->default_val(1510);
  sub.add_option("--data-port", o->server.data_port, "Data port frames are sent to (Motive: 1511)")->default_val(1511)
      ->check(CLI::Range(1, base::kMaxPort));
  sub.add_option("--multicast", o->multicast, "Multicast group for frames (default 239.255.42.99)");
  sub.add_flag("--unicast", o->unicast, "Send frames to each connected client instead of a multicast group");
  sub.add_option("--natnet-version", o->version, "Packet layout to write: 2.0-4.1 (3.0 is checked on real Motive traffic)")
      ->default_val("3.0");
  sub.add_option("--rate", o->server.rate_hz, "Frames per second (default: the recording's own rate)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--speed", o->server.speed, "Send frames this many times faster (timestamps stay the take's)")
      ->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_flag("--loop", o->server.loop, "Start the take again at its end");
  sub.add_option("--wait-client", o->server.wait_client_s,
                 "Before the first frame, wait up to S seconds for a client to read the model definitions")
      ->default_val(0.0);
  sub.add_option("--markers", o->server.max_markers, "Serve only the first N markers (0 = all)")->default_val(0)
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--asset", o->server.asset, "Skeleton / marker set name (default: the subject, else the file stem)");
  sub.add_flag("--quiet", o->quiet, "No progress lines on stderr");
  return [o] { return runServe(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(natnet_serve, "natnet-serve", "Serve a recording over NatNet as OptiTrack Motive would (a simulator)",
                        configureServe);

}  // namespace aspace::cli

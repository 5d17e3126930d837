#pragma once
// NatNetServer: a NatNet server serving a recording as OptiTrack Motive streams a live take
// (`aspace natnet-serve FILE`), for tests, benchmarks and trying aspace without a camera system.
// It answers on its command port as Motive does: ServerInfo to Connect and Discovery (NatNet
// version, a high-resolution clock, data port, multicast group), ModelDef to RequestModelDef, the
// frame rate to "FrameRate", echoes with its clock, UnrecognizedRequest otherwise. Frames go
// multicast to the group's data port, or unicast to each connected client's command address,
// paced on an absolute schedule at the recording's rate (resampled like `aspace capture`), with
// Motive's conventions: metres, Y up (a Z-up recording is turned, exactly, by a quarter turn about
// x), the subject as a skeleton asset whose marker set lists the recording's labels, every marker
// as a labelled marker (model 1, marker 1..n; a missing one flagged occluded), the take's time as
// the frame timestamp and the exposure, receipt and transmit times on its clock. Packets are
// written by NatNetEncoder. One thread: commands are answered between frames.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/Recording.h"
#include "aspace/acquisition/natnet/NatNetMessages.h"
#include "aspace/acquisition/natnet/UdpSocket.h"

namespace aspace::acquisition::natnet {

struct NatNetServerOptions {
  std::string local = "127.0.0.1";  ///< address the command socket binds; multicast leaves from it
  std::uint16_t command_port = Protocol::kCommandPort;  ///< 0: any free port (tests)
  std::uint16_t data_port = Protocol::kDataPort;
  bool multicast = true;            ///< false: unicast to each connected client
  std::string group = Protocol::kMulticastGroup;
  int multicast_ttl = 1;            ///< hops; 1 keeps frames on the local network
  Version version = Protocol::kClientDefault;  ///< layout of the packets it writes
  double rate_hz = 0;               ///< frames per second; 0 = the recording's own rate
  double speed = 1.0;               ///< 2 = frames twice as often (timestamps stay the take's)
  bool loop = false;                ///< start the take again at its end (timestamps keep increasing)
  double wait_client_s = 0;         ///< before the first frame, wait up to this for a client to read the model definitions (then 0.1 s more for its other requests)
  int max_markers = 0;              ///< serve only the first N markers (0 = all)
  std::string asset;                ///< skeleton / marker set name; "" = the recording's subject, else the file stem
  std::uint64_t clock_hz = 10'000'000;  ///< the high-resolution clock's frequency
  std::size_t max_clients = 16;     ///< unicast clients remembered (the oldest is forgotten)
  double client_timeout_s = 5.0;    ///< a unicast client silent this long is forgotten
};

struct NatNetServerCounters {
  std::uint64_t frames_sent = 0;
  std::uint64_t send_failures = 0;  ///< datagrams the socket refused
  std::uint64_t connects = 0;
  std::uint64_t definitions_sent = 0;
  std::uint64_t requests = 0;       ///< other commands answered
  std::uint64_t malformed = 0;      ///< command packets that broke the layout (counted, skipped)
  std::int64_t max_late_ns = 0;     ///< worst frame lateness against the schedule
};

class NatNetServer {
 public:
  /// Resamples the recording and binds the sockets. Throws std::invalid_argument for bad options
  /// (naming the option) and UdpError when a port cannot be bound.
  NatNetServer(const Recording& recording, NatNetServerOptions options);

  /// Serves until the take ends (never when looping) or `stop()` returns true (checked at least
  /// every 20 ms).
  NatNetServerCounters run(const std::function<bool()>& stop);

  Ipv4Endpoint commandEndpoint() const { return command_.localEndpoint(); }
  const NatNetServerOptions& options() const { return options_; }
  const ModelDefinitions& definitions() const { return definitions_; }
  const ServerInfo& serverInfo() const { return info_; }
  int framesPerPass() const { return source_.framesPerPass(); }
  double rateHz() const { return source_.rate(); }
  const std::vector<std::string>& labels() const { return labels_; }
  const std::string& asset() const { return asset_; }
  /// Frame k of pass `pass`, as it would be sent (clock stamps left 0).
  void frame(int k, std::uint32_t pass, FrameOfData& out) const;

 private:
  struct Client {
    Ipv4Endpoint address;
    std::int64_t last_seen_ns = 0;
    bool read_definitions = false;
  };
  void serveCommands(std::int64_t until_ns, const std::function<bool()>& stop);
  void answer(std::span<const std::uint8_t> packet, const Ipv4Endpoint& from, std::int64_t now_ns);
  Client& client(const Ipv4Endpoint& from, std::int64_t now_ns);
  void sendFrame(int k, std::uint32_t pass, std::int64_t due_ns);
  std::uint64_t ticks(std::int64_t monotonic_ns) const;
  bool anyClientReady() const;

  NatNetServerOptions options_;
  FileFrameSource source_;
  std::vector<std::string> labels_;
  std::string asset_;
  char turn_ = 0;  // 'z': Z-up recording turned to Y up; 'x': X-up turned
  ModelDefinitions definitions_;
  ServerInfo info_;
  UdpSocket command_;
  UdpSocket data_;  // multicast sender
  Ipv4Endpoint group_;
  std::vector<Client> clients_;
  std::vector<std::uint8_t> buffer_;
  std::vector<std::uint8_t> out_;
  proto::MarkerFrame resampled_;
  FrameOfData frame_;
  NatNetServerCounters counters_;
};

}  // namespace aspace::acquisition::natnet

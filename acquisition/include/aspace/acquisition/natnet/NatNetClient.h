#pragma once
// NatNetClient: the client side of a NatNet session, without sockets. It is told every datagram
// that arrives (consume) and the time (tick), and says what to send to the server's command port
// through a callback: Connect until the server answers with its ServerInfo (protocol version,
// high-resolution clock frequency, data port, multicast group), then RequestModelDef and
// "FrameRate", echoes for the round-trip time, keep-alives when unicast. Frames become MarkerFrames
// for the sink in the layout of the model definitions (NatNetMarkerLayout), stamped with the
// camera exposure time on this host's clock. Frame-number jumps are counted as gaps, a number going
// back as a restart of the server's timeline (a new pass), the same number again as a duplicate
// (dropped, counted); the tracked-models-changed flag, a
// restart or a reconnection makes it read the definitions again, and a changed layout is a new
// descriptor. Silence from the server is a disconnection: it reports it and reconnects. A packet
// that breaks the layout is counted and skipped, never thrown.
//
// NatNetFrameSource puts it on UDP sockets; the tests feed it the real Motive traffic directly.
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "aspace/acquisition/FrameSource.h"
#include "aspace/acquisition/natnet/NatNetDecoder.h"
#include "aspace/acquisition/natnet/NatNetMarkerLayout.h"
#include "aspace/wire.pb.h"

namespace aspace::acquisition::natnet {

struct NatNetClientOptions {
  std::string client_name = "aspace";
  Version version = Protocol::kClientDefault;  ///< announced in Connect
  std::string up_axis = "y";    ///< SessionInfo.up_axis: Motive streams Y up unless told otherwise
  bool unicast = false;         ///< send keep-alives even if the server says it multicasts (a unicast server forgets silent clients)
  double retry_s = 0.25;        ///< Connect / RequestModelDef / FrameRate sent again after this without answer
  double echo_interval_s = 0.25;
  double keepalive_interval_s = 1.0;
  double silence_s = 0.5;       ///< nothing from the server this long: disconnected, reconnecting
  double rate_wait_s = 0.5;     ///< no answer to FrameRate this long: rate from the frames' timestamps
};

/// What the client counted (SourceCounters holds the part every source reports).
struct NatNetCounters {
  std::uint64_t packets = 0;          ///< datagrams consumed
  std::uint64_t malformed = 0;        ///< refused by the decoder (counted, skipped)
  std::uint64_t frames_seen = 0;      ///< FrameOfData decoded
  std::uint64_t frames = 0;           ///< MarkerFrames handed to the sink
  std::uint64_t frames_early = 0;     ///< dropped before the server's info or model definitions were known
  std::uint64_t gaps = 0;             ///< forward jumps of the server's frame number
  std::uint64_t frames_lost = 0;      ///< numbers skipped by those jumps
  std::uint64_t duplicates = 0;       ///< a frame number again (the same frame delivered twice): dropped
  std::uint64_t timeline_restarts = 0;  ///< frame number went back (server restart, looped take)
  std::uint64_t descriptors = 0;      ///< descriptors handed to the sink
  std::uint64_t definitions = 0;      ///< ModelDef packets accepted
  std::uint64_t models_changed = 0;   ///< frames carrying the tracked-models-changed flag
  std::uint64_t reconnects = 0;       ///< silences after which the client connected again
  std::uint64_t unlabelled_markers = 0;  ///< labelled-marker entries of model 0, skipped
  std::uint64_t unknown_markers = 0;  ///< entries of a model or marker id the definitions lack
  std::uint64_t occluded_markers = 0; ///< placed but flagged occluded (published as missing)
  std::uint64_t ignored = 0;          ///< other messages (responses nobody asked for, unknown ids)
};

class NatNetClient {
 public:
  using SendCommand = std::function<void(std::span<const std::uint8_t>)>;

  /// `server` names the server in messages ("127.0.0.1:1510"); `send` delivers a packet to its
  /// command port.
  NatNetClient(FrameSink& sink, SendCommand send, std::string server, NatNetClientOptions options = {});
  void rebind(FrameSink& sink) { sink_ = &sink; }

  /// One datagram received at arrival_ns (host monotonic clock).
  void consume(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns);
  /// Sends what is due and notices silence; call every few milliseconds. Returns the next time
  /// something is due (monotonic ns), for the caller's wait.
  std::int64_t tick(std::int64_t now_ns);
  /// Forgets the session (before stopping): the next tick connects afresh.
  void reset();

  bool connected() const { return has_server_; }
  const ServerInfo& serverInfo() const { return server_info_; }
  /// +1 each time a ServerInfo arrives (the caller re-reads the data port and group).
  std::uint64_t serverInfoGeneration() const { return server_generation_; }
  const NatNetMarkerLayout& layout() const { return layout_; }
  bool hasDescriptor() const { return counters_.descriptors > 0; }
  const proto::SessionInfo& descriptor() const { return descriptor_; }
  double rateHz() const { return rate_hz_; }
  /// Half the shortest round trip of the recent echoes (ns), 0 before any: the one-way transit
  /// taken off the exposure time.
  std::int64_t transitNs() const;
  const NatNetCounters& counters() const { return counters_; }
  SourceCounters sourceCounters() const;
  /// Why the most recent packet was refused ("" if none was).
  const std::string& lastError() const { return last_error_; }
  const std::string& server() const { return server_; }

 private:
  void send(const std::vector<std::uint8_t>& packet) { send_(std::span<const std::uint8_t>(packet.data(), packet.size())); }
  void onServerInfo(std::span<const std::uint8_t> datagram);
  void onDefinitions(std::span<const std::uint8_t> datagram);
  void onResponse(std::span<const std::uint8_t> datagram);
  void onFrame(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns);
  void onEcho(std::span<const std::uint8_t> datagram, std::int64_t arrival_ns);
  void wantDefinitions();
  void maybeDescribe(std::int64_t now_ns);
  void noteRate(double timestamp_s, std::int32_t frame_number);
  std::int64_t captureNs(const FrameOfData& f, std::int64_t arrival_ns) const;
  void refuse(const std::string& why);

  FrameSink* sink_;
  SendCommand send_;
  std::string server_;
  NatNetClientOptions options_;
  NatNetDecoder decoder_;
  std::vector<std::uint8_t> out_;  // reused for commands

  // Connection.
  bool has_server_ = false;
  ServerInfo server_info_;
  std::uint64_t server_generation_ = 0;
  std::int64_t last_packet_ns_ = 0;
  std::int64_t next_connect_ns_ = 0;
  std::int64_t next_echo_ns_ = 0;
  std::int64_t next_keepalive_ns_ = 0;
  bool announced_ = false;
  bool reported_connected_ = false;

  // Definitions and rate.
  bool definitions_wanted_ = true;
  std::int64_t next_definitions_ns_ = 0;
  bool hold_frames_ = true;  // until the definitions after a (re)connection have arrived
  NatNetMarkerLayout layout_;
  bool has_layout_ = false;
  double rate_hz_ = 0;
  bool rate_pending_ = false;
  int rate_requests_ = 0;
  std::int64_t next_rate_ns_ = 0;
  std::int64_t rate_deadline_ns_ = 0;
  double rate_from_frames_hz_ = 0;
  double last_timestamp_s_ = 0;
  std::int32_t last_timestamp_frame_ = 0;
  bool has_timestamp_ = false;
  proto::SessionInfo descriptor_;

  // Frames.
  FrameOfData frame_;         // reused: decoding into it allocates nothing once warmed up
  proto::MarkerFrame marker_frame_;
  bool has_frame_number_ = false;
  std::int32_t last_frame_number_ = 0;
  std::uint32_t pass_ = 0;

  // Echo round trips (ns), the last few.
  std::int64_t rtt_ns_[8] = {};
  int rtt_count_ = 0;
  int rtt_next_ = 0;

  NatNetCounters counters_;
  std::string last_error_;
};

}  // namespace aspace::acquisition::natnet

#pragma once
// NatNetFrameSource: an OptiTrack Motive server (or anything speaking NatNet) as a live FrameSource
// (`aspace capture --natnet HOST[:CMDPORT] [--multicast GROUP] [--local IF]`). A command socket
// talks to the server's command port; a data socket receives frames, joined to the multicast group
// the server names (or --multicast) or, when the server streams unicast, on an ephemeral port it
// also sends keep-alives from. Frames are taken from either socket. Everything happens on the
// thread that calls pump(): poll() on both sockets, each datagram timestamped as recvfrom returns
// and handed to NatNetClient, so a frame is decoded and published by the same call, with no queue
// hop and no lock. Buffers are bounded: one receive buffer of the largest UDP payload, reused; the
// kernel's queue is SO_RCVBUF (asked for 4 MiB). The session survives Motive restarting and the
// network going away: the sink hears SOURCE_DISCONNECTED and then SOURCE_CONNECTED again.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "aspace/acquisition/FrameSource.h"
#include "aspace/acquisition/natnet/NatNetClient.h"
#include "aspace/acquisition/natnet/UdpSocket.h"

namespace aspace::acquisition::natnet {

struct NatNetSourceOptions {
  Ipv4Endpoint server;           ///< address and command port
  std::string multicast_group;   ///< "" = the group the server names (239.255.42.99 for a 2.x server)
  std::string local_interface;   ///< address of the local interface for sockets and the group ("" = any; the group
                                 ///< is then joined on the interface the route to the server leaves by)
  int receive_buffer_bytes = 4 << 20;
  NatNetClientOptions client;
};

class NatNetFrameSource : public FrameSource {
 public:
  /// Opens the command socket; throws UdpError when it cannot (a bad --local address, say).
  explicit NatNetFrameSource(NatNetSourceOptions options);
  ~NatNetFrameSource() override;

  Timing timing() const override { return Timing::Live; }
  std::string name() const override { return "natnet " + options_.server.str(); }
  PumpResult pump(FrameSink& sink, int timeout_ms) override;
  SourceCounters counters() const override;
  void stop() override;

  const NatNetClient& client() const { return client_; }
  /// The receive buffer the kernel granted the data socket (0 before it is open).
  int receiveBufferBytes() const { return granted_rcvbuf_; }
  /// Where frames are expected ("239.255.42.99:1511 (multicast)"), "" before the server answered.
  const std::string& dataPath() const { return data_path_; }

 private:
  class Relay : public FrameSink {
   public:
    void onDescriptor(const proto::SessionInfo& d) override {
      delivered = true;
      target->onDescriptor(d);
    }
    void onFrame(proto::MarkerFrame& f) override {
      delivered = true;
      target->onFrame(f);
    }
    void onSourceState(proto::SourceState s, const std::string& detail) override {
      delivered = true;
      target->onSourceState(s, detail);
    }
    FrameSink* target = nullptr;
    bool delivered = false;
  };
  void openDataSocket();
  void drain(UdpSocket& socket);

  NatNetSourceOptions options_;
  Relay relay_;
  UdpSocket command_;
  UdpSocket data_;
  NatNetClient client_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t data_generation_ = 0;
  std::uint64_t socket_errors_ = 0;  // truncated datagrams, receive errors
  int granted_rcvbuf_ = 0;
  std::string data_path_;
  bool stopped_ = false;
};

}  // namespace aspace::acquisition::natnet

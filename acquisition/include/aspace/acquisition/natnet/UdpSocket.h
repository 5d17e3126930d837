#pragma once
// UdpSocket: a non-blocking IPv4 UDP socket on plain POSIX calls, with the options a NatNet client
// or server sets (docs/natnet.md, "Sockets"): the receive buffer, address reuse for shared
// multicast ports, group membership on one interface, the multicast interface, loopback and TTL
// for sending. Errors the caller must act on throw UdpError naming the call and address; a send
// that fails returns false (the caller counts it).
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>

namespace aspace::acquisition::natnet {

class UdpError : public std::runtime_error {
 public:
  explicit UdpError(const std::string& message) : std::runtime_error(message) {}
};

/// An IPv4 address and port, address in network byte order.
struct Ipv4Endpoint {
  std::uint32_t address = 0;
  std::uint16_t port = 0;

  /// "HOST" or "HOST:PORT" (a dotted address or a name, resolved now); `default_port` when none.
  /// Throws std::invalid_argument naming the text when it cannot be resolved or the port is bad.
  static Ipv4Endpoint parse(const std::string& text, std::uint16_t default_port);
  /// A dotted address or a name alone, port 0.
  static Ipv4Endpoint host(const std::string& text) { return parse(text, 0); }
  std::string str() const;         ///< "127.0.0.1:1510"
  std::string addressStr() const;  ///< "127.0.0.1"
  bool isMulticast() const;
  friend bool operator==(const Ipv4Endpoint&, const Ipv4Endpoint&) = default;
};

class UdpSocket {
 public:
  UdpSocket();  ///< AF_INET, SOCK_DGRAM, non-blocking, close-on-exec
  ~UdpSocket();
  UdpSocket(UdpSocket&& other) noexcept;
  UdpSocket& operator=(UdpSocket&& other) noexcept;
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// SO_REUSEADDR: several receivers of one multicast port on a host. Before bind().
  void setReuseAddress(bool on);
  /// SO_RCVBUF; returns what the kernel granted (it caps the request at net.core.rmem_max, and
  /// reports twice the usable size).
  int setReceiveBuffer(int bytes);
  void bind(const Ipv4Endpoint& local);
  /// IP_ADD_MEMBERSHIP of `group` on the interface with address `interface_address` (0 = any).
  void joinMulticast(std::uint32_t group, std::uint32_t interface_address);
  /// Sending side: IP_MULTICAST_IF, IP_MULTICAST_LOOP, IP_MULTICAST_TTL.
  void setMulticastInterface(std::uint32_t interface_address);
  void setMulticastLoop(bool on);
  void setMulticastTtl(int ttl);

  Ipv4Endpoint localEndpoint() const;
  /// The address of the local interface the routing table would send to `destination` from (no
  /// packet is sent); 0 when there is no route.
  static std::uint32_t localAddressTowards(const Ipv4Endpoint& destination);
  bool sendTo(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to);
  /// One datagram into `buffer` without waiting: its length, or -1 when none is queued. A
  /// datagram longer than the buffer is cut and `*truncated` set. Throws UdpError on a socket
  /// error other than "nothing queued".
  std::ptrdiff_t receive(std::span<std::uint8_t> buffer, Ipv4Endpoint* from, bool* truncated);
  int fd() const { return fd_; }
  bool isOpen() const { return fd_ >= 0; }
  void close();

 private:
  int fd_ = -1;
};

}  // namespace aspace::acquisition::natnet

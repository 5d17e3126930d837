#include "aspace/acquisition/natnet/UdpSocket.h"

#include "aspace/base/NetworkPort.h"

#include <arpa/inet.h>
#include <cerrno>
#include <cstring>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>

namespace aspace::acquisition::natnet {
namespace {

std::string errnoText(int e) { return std::strerror(e); }

sockaddr_in toSockaddr(const Ipv4Endpoint& e) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = e.address;
  a.sin_port = htons(e.port);
  return a;
}

std::string dotted(std::uint32_t address) {
  char buf[INET_ADDRSTRLEN] = {};
  in_addr a{};
  a.s_addr = address;
  ::inet_ntop(AF_INET, &a, buf, sizeof buf);
  return buf;
}

}  // namespace

Ipv4Endpoint Ipv4Endpoint::parse(const std::string& text, std::uint16_t default_port) {
  std::string host = text;
  std::uint16_t port = default_port;
  if (const auto colon = text.rfind(':'); colon != std::string::npos) {
    host = text.substr(0, colon);
    const std::string p = text.substr(colon + 1);
    unsigned value = 0;
    const auto [end, ec] = std::from_chars(p.data(), p.data() + p.size(), value);
    if (p.empty() || ec != std::errc() || end != p.data() + p.size() || value == 0 || value > static_cast<unsigned>(base::kMaxPort))
      throw std::invalid_argument("'" + text + "': port '" + p + "' is not a number 1-65535");
    port = static_cast<std::uint16_t>(value);
  }
  if (host.empty()) throw std::invalid_argument("'" + text + "': expected HOST[:PORT], found no host");
  Ipv4Endpoint e;
  e.port = port;
  in_addr a{};
  if (::inet_pton(AF_INET, host.c_str(), &a) == 1) {
    e.address = a.s_addr;
    return e;
  }
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* found = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), nullptr, &hints, &found);
  if (rc != 0 || !found)
    throw std::invalid_argument("'" + text + "': cannot resolve host '" + host + "' to an IPv4 address (" +
                                ::gai_strerror(rc) + ")");
  e.address = reinterpret_cast<const sockaddr_in*>(found->ai_addr)->sin_addr.s_addr;
  ::freeaddrinfo(found);
  return e;
}

std::string Ipv4Endpoint::addressStr() const { return dotted(address); }
std::string Ipv4Endpoint::str() const { return dotted(address) + ":" + std::to_string(port); }
bool Ipv4Endpoint::isMulticast() const { return (ntohl(address) >> 28) == 0xE; }

UdpSocket::UdpSocket() {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, IPPROTO_UDP);
  if (fd_ < 0) throw UdpError("socket(AF_INET, SOCK_DGRAM): " + errnoText(errno));
}

UdpSocket::~UdpSocket() { close(); }

UdpSocket::UdpSocket(UdpSocket&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }

UdpSocket& UdpSocket::operator=(UdpSocket&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void UdpSocket::close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

void UdpSocket::setReuseAddress(bool on) {
  const int v = on ? 1 : 0;
  if (::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &v, sizeof v) != 0)
    throw UdpError("setsockopt(SO_REUSEADDR): " + errnoText(errno));
}

int UdpSocket::setReceiveBuffer(int bytes) {
  ::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &bytes, sizeof bytes);  // capped silently by the kernel
  int granted = 0;
  socklen_t len = sizeof granted;
  ::getsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &granted, &len);
  return granted;
}

void UdpSocket::bind(const Ipv4Endpoint& local) {
  const sockaddr_in a = toSockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0)
    throw UdpError("cannot bind UDP " + local.str() + ": " + errnoText(errno));
}

void UdpSocket::joinMulticast(std::uint32_t group, std::uint32_t interface_address) {
  ip_mreq m{};
  m.imr_multiaddr.s_addr = group;
  m.imr_interface.s_addr = interface_address;
  if (::setsockopt(fd_, IPPROTO_IP, IP_ADD_MEMBERSHIP, &m, sizeof m) != 0)
    throw UdpError("cannot join multicast group " + dotted(group) + " on interface " + dotted(interface_address) + ": " +
                   errnoText(errno) + " (give the interface's address with --local)");
}

void UdpSocket::setMulticastInterface(std::uint32_t interface_address) {
  in_addr a{};
  a.s_addr = interface_address;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_IF, &a, sizeof a) != 0)
    throw UdpError("setsockopt(IP_MULTICAST_IF " + dotted(interface_address) + "): " + errnoText(errno));
}

void UdpSocket::setMulticastLoop(bool on) {
  const unsigned char v = on ? 1 : 0;
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_LOOP, &v, sizeof v) != 0)
    throw UdpError("setsockopt(IP_MULTICAST_LOOP): " + errnoText(errno));
}

void UdpSocket::setMulticastTtl(int ttl) {
  const unsigned char v = static_cast<unsigned char>(ttl);
  if (::setsockopt(fd_, IPPROTO_IP, IP_MULTICAST_TTL, &v, sizeof v) != 0)
    throw UdpError("setsockopt(IP_MULTICAST_TTL): " + errnoText(errno));
}

Ipv4Endpoint UdpSocket::localEndpoint() const {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  if (::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len) != 0) return {};
  return {a.sin_addr.s_addr, ntohs(a.sin_port)};
}

std::uint32_t UdpSocket::localAddressTowards(const Ipv4Endpoint& destination) {
  // connect() on a UDP socket only asks the routing table; getsockname() then names the source.
  UdpSocket probe;
  Ipv4Endpoint to = destination;
  if (to.port == 0) to.port = 9;
  const sockaddr_in a = toSockaddr(to);
  if (::connect(probe.fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0) return 0;
  return probe.localEndpoint().address;
}

bool UdpSocket::sendTo(std::span<const std::uint8_t> bytes, const Ipv4Endpoint& to) {
  const sockaddr_in a = toSockaddr(to);
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL, reinterpret_cast<const sockaddr*>(&a), sizeof a);
  return n == static_cast<ssize_t>(bytes.size());
}

std::ptrdiff_t UdpSocket::receive(std::span<std::uint8_t> buffer, Ipv4Endpoint* from, bool* truncated) {
  sockaddr_in a{};
  socklen_t len = sizeof a;
  // MSG_TRUNC: the datagram's real length, so a cut one is known as such.
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC, reinterpret_cast<sockaddr*>(&a), &len);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return -1;
    // A previous send's ICMP "port unreachable" surfaces here on Linux: not a receive failure.
    if (errno == ECONNREFUSED) return -1;
    throw UdpError("recvfrom on UDP " + localEndpoint().str() + ": " + errnoText(errno));
  }
  if (from) *from = {a.sin_addr.s_addr, ntohs(a.sin_port)};
  if (truncated) *truncated = static_cast<std::size_t>(n) > buffer.size();
  return std::min<std::ptrdiff_t>(n, static_cast<std::ptrdiff_t>(buffer.size()));
}

}  // namespace aspace::acquisition::natnet

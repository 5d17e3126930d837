#include "aspace/acquisition/natnet/NatNetProtocol.h"

#include <charconv>
#include <stdexcept>

namespace aspace::acquisition::natnet {

std::string messageName(std::uint16_t id) {
  switch (static_cast<MessageId>(id)) {
    case MessageId::Connect: return "Connect";
    case MessageId::ServerInfo: return "ServerInfo";
    case MessageId::Request: return "Request";
    case MessageId::Response: return "Response";
    case MessageId::RequestModelDef: return "RequestModelDef";
    case MessageId::ModelDef: return "ModelDef";
    case MessageId::RequestFrameOfData: return "RequestFrameOfData";
    case MessageId::FrameOfData: return "FrameOfData";
    case MessageId::MessageString: return "MessageString";
    case MessageId::Disconnect: return "Disconnect";
    case MessageId::KeepAlive: return "KeepAlive";
    case MessageId::DisconnectByTimeout: return "DisconnectByTimeout";
    case MessageId::EchoRequest: return "EchoRequest";
    case MessageId::EchoResponse: return "EchoResponse";
    case MessageId::Discovery: return "Discovery";
    case MessageId::UnrecognizedRequest: return "UnrecognizedRequest";
  }
  return "message " + std::to_string(id);
}

std::string Version::str() const {
  return std::to_string(parts[0]) + "." + std::to_string(parts[1]) + "." + std::to_string(parts[2]) + "." +
         std::to_string(parts[3]);
}

Version Version::parse(std::string_view text) {
  Version v;
  std::size_t part = 0;
  const char* p = text.data();
  const char* end = text.data() + text.size();
  const auto bad = [&] {
    return std::invalid_argument("NatNet version '" + std::string(text) +
                                 "': expected MAJOR[.MINOR[.BUILD[.REVISION]]] of numbers 0-255, e.g. 3.0");
  };
  if (text.empty()) throw bad();
  while (true) {
    unsigned value = 0;
    const auto [next, ec] = std::from_chars(p, end, value);
    if (ec != std::errc() || next == p || value > 255 || part == 4) throw bad();
    v.parts[part++] = static_cast<std::uint8_t>(value);
    p = next;
    if (p == end) break;
    if (*p != '.') throw bad();
    ++p;
  }
  return v;
}

}  // namespace aspace::acquisition::natnet

// libFuzzer target for the NatNet decoder and client. Byte 0 picks the protocol version the
// packet is read as (2.0 ... 4.1); the rest is one UDP datagram. Checked on every input, beyond
// "no crash, no sanitizer report, no unbounded allocation" (a packet may ask for no more memory
// than its own length):
//   - a packet the decoder refuses throws NatNetError and nothing else;
//   - a packet it accepts encodes back to the same bytes (floats read as floats: before 2.7 a
//     NaN timestamp may come back quietened, so there only re-encoding is checked to be stable);
//   - a NatNet client primed with a server and its definitions takes the datagram without
//     throwing, and every frame it hands on matches its descriptor (3 x labels values, one flag
//     per marker, a flagged marker NaN).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "aspace/acquisition/natnet/NatNetClient.h"
#include "aspace/acquisition/natnet/NatNetDecoder.h"
#include "aspace/acquisition/natnet/NatNetEncoder.h"

using namespace aspace;
using namespace aspace::acquisition::natnet;

namespace {

const Version kVersions[] = {{2, 0}, {2, 1}, {2, 3}, {2, 6}, {2, 7}, {2, 9}, {2, 11}, {3, 0}, {3, 1}, {4, 0}, {4, 1}};

struct CheckingSink : acquisition::FrameSink {
  int markers = 0;
  void onDescriptor(const proto::SessionInfo& d) override {
    if (d.labels_size() == 0 || !(d.rate_hz() > 0)) std::abort();
    markers = d.labels_size();
  }
  void onFrame(proto::MarkerFrame& f) override {
    if (f.xyz_size() != 3 * markers || f.missing_size() != markers || f.residual_size() != markers) std::abort();
    for (int m = 0; m < markers; ++m)
      if (f.missing(m) && !std::isnan(f.xyz(3 * m))) std::abort();
  }
  void onSourceState(proto::SourceState, const std::string&) override {}
};

std::vector<std::uint8_t> primer(const Version& v, int which) {
  std::vector<std::uint8_t> out;
  if (which == 0) {
    ServerInfo info;
    info.sender.setName("fuzz");
    info.sender.natnet_version = v;
    info.has_connection_info = true;
    info.clock_frequency_hz = 1000000;
    info.data_port = 1511;
    info.multicast = 1;
    NatNetEncoder(v).encode({static_cast<std::uint16_t>(MessageId::ServerInfo), info}, out);
  } else if (which == 1) {
    ModelDefinitions m;
    RigidBodyDescription rb;
    rb.name = "Body";
    rb.id = 2;
    m.datasets.push_back(rb);
    m.datasets.push_back(MarkerSetDescription{"Body", {"A", "B", "C"}});
    m.datasets.push_back(MarkerSetDescription{"Loose", {"D"}});
    NatNetEncoder(v).encode({static_cast<std::uint16_t>(MessageId::ModelDef), m}, out);
  } else {
    NatNetEncoder::responseFloat(120.0f, out);
  }
  return out;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Version version = kVersions[data[0] % (sizeof kVersions / sizeof kVersions[0])];
  const std::span<const std::uint8_t> datagram(data + 1, size - 1);

  const NatNetDecoder decoder(version);
  const NatNetEncoder encoder(version);
  try {
    const Packet p = decoder.decode(datagram);
    std::vector<std::uint8_t> again, twice;
    encoder.encode(p, again);
    const bool old_float_time = p.id == static_cast<std::uint16_t>(MessageId::FrameOfData) && !version.atLeast(2, 7);
    if (!old_float_time && !std::equal(again.begin(), again.end(), datagram.begin(), datagram.end())) std::abort();
    encoder.encode(decoder.decode({again.data(), again.size()}), twice);
    if (twice != again) std::abort();
  } catch (const NatNetError&) {
  }

  CheckingSink sink;
  NatNetClient client(sink, [](std::span<const std::uint8_t>) {}, "fuzz");
  std::int64_t t = 1'000'000'000;
  for (int k = 0; k < 3; ++k) {
    const auto p = primer(version, k);
    client.tick(t);
    client.consume({p.data(), p.size()}, t);
    t += 1'000'000;
  }
  client.tick(t);
  client.consume(datagram, t);
  client.tick(t + 1'000'000);
  return 0;
}

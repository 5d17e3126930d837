// libFuzzer target for the USB device framing and the shared device path. Byte 0 picks the
// transfer size (1..256) the rest is cut into; the rest is the device byte stream. Checked on every
// input, beyond "no crash, no sanitizer report, no unbounded allocation":
//   - every byte is accounted: bytes == message bytes + skipped + buffered;
//   - the decoder is chunking-invariant: the same stream in one piece yields the same messages;
//   - every frame the sink sees matches the descriptor (3 x labels xyz, one flag per marker) and
//     a flagged marker is NaN.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "aspace/acquisition/DeviceFrameDecoder.h"
#include "aspace/acquisition/DeviceFrameSource.h"

using namespace aspace::acquisition;

namespace {

struct CheckingSink : FrameSink {
  void onSourceState(aspace::proto::SourceState, const std::string&) override {}  // DeviceFrameSource never calls it
  int markers = 0;
  void onDescriptor(const aspace::proto::SessionInfo& info) override {
    if (info.labels_size() == 0 || !(info.rate_hz() > 0)) std::abort();
    markers = info.labels_size();
  }
  void onFrame(aspace::proto::MarkerFrame& f) override {
    if (f.xyz_size() != 3 * markers || f.missing_size() != markers) std::abort();
    for (int m = 0; m < markers; ++m)
      if (f.missing(m) && !std::isnan(f.xyz(3 * m))) std::abort();
  }
};

void checkAccounting(const DeviceFrameDecoder& d) {
  const auto& c = d.counters();
  if (c.bytes != c.message_bytes + c.skipped_bytes + d.buffered()) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::size_t chunk = 1 + data[0];
  const std::span<const std::uint8_t> stream(data + 1, size - 1);

  // The whole path, chunked as transfers would deliver it.
  CheckingSink sink;
  DeviceFrameSource source(sink, 4096);
  for (std::size_t at = 0; at < stream.size(); at += chunk)
    source.consume(stream.subspan(at, std::min(chunk, stream.size() - at)), static_cast<std::int64_t>(at));
  checkAccounting(source.decoder());

  // The bare decoder, chunked and in one piece: identical messages.
  std::vector<std::uint32_t> chunked, whole;
  DeviceFrameDecoder a(4096), b(4096);
  for (std::size_t at = 0; at < stream.size(); at += chunk)
    a.feed(stream.subspan(at, std::min(chunk, stream.size() - at)),
           [&](const DeviceMessage& m) { chunked.push_back(m.counter ^ std::uint32_t(m.payload.size()) << 16); });
  b.feed(stream, [&](const DeviceMessage& m) { whole.push_back(m.counter ^ std::uint32_t(m.payload.size()) << 16); });
  if (chunked != whole) std::abort();
  if (a.counters().skipped_bytes != b.counters().skipped_bytes || a.buffered() != b.buffered()) std::abort();
  checkAccounting(a);
  return 0;
}

#include "aspace/replay/McapSession.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <map>
#include <nlohmann/json.hpp>

#include "aspace/base/UniqueFd.h"
#include "aspace/replay/McapFormat.h"
#include "aspace/replay/McapReader.h"
#include "aspace/replay/McapWriter.h"
#include "aspace/replay/SessionError.h"
#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/WireCodec.h"
#include "aspace/stream/WireSchema.h"

namespace aspace::replay {

namespace {

/// The recorder's monotonic clock against the wall clock: the RecorderInfo record's receive time
/// and the start it states; for a file without one, the header's creation time and the first record.
struct ClockOrigin {
  std::int64_t monotonic_ns = 0, unix_ns = 0;
  std::string recorder_info;
  std::uint64_t toUnix(std::int64_t monotonic) const {
    const std::int64_t t = unix_ns + (monotonic - monotonic_ns);
    return t > 0 ? static_cast<std::uint64_t>(t) : 0;
  }
};

ClockOrigin clockOrigin(const SessionFile& file) {
  ClockOrigin o;
  bool found = false, first = true;
  file.forEach(SessionFile::kFirstRecord, [&](const RecordView& r) {
    if (first) {
      o.monotonic_ns = r.receive_ns;
      o.unix_ns = file.createdUnixNs();
      first = false;
    }
    if (r.type == RecordType::RecorderInfo) {
      o.recorder_info = std::string(r.body);
      const auto j = nlohmann::json::parse(r.body, nullptr, false);
      if (j.is_object() && j.contains("started_unix_ns") && j["started_unix_ns"].is_number_integer()) {
        o.monotonic_ns = r.receive_ns;
        o.unix_ns = j["started_unix_ns"].get<std::int64_t>();
        found = true;
      }
      return false;
    }
    return r.type != RecordType::Message;  // the recorder writes its information before any message
  });
  (void)found;
  return o;
}

/// The publisher's send time, when it is a time of the recorder's host: before the receipt and
/// not absurdly long before it (another host's monotonic clock is unrelated to ours).
std::int64_t publishedNs(const stream::WireMessage& m) {
  if (const auto* i = std::get_if<proto::SessionInfo>(&m)) return i->published_ns();
  if (const auto* f = std::get_if<proto::MarkerFrame>(&m)) return f->latency().published_ns();
  if (const auto* p = std::get_if<proto::PhaseState>(&m)) return p->latency().published_ns();
  if (const auto* e = std::get_if<proto::PhaseEvent>(&m)) return e->latency().published_ns();
  return 0;
}
constexpr std::int64_t kSameHostWindowNs = 60'000'000'000;

std::uint32_t wireSequence(const stream::WireMessage& m, std::uint32_t fallback) {
  if (const auto* f = std::get_if<proto::MarkerFrame>(&m)) return static_cast<std::uint32_t>(f->sequence());
  if (const auto* p = std::get_if<proto::PhaseState>(&m)) return static_cast<std::uint32_t>(p->sequence());
  if (const auto* e = std::get_if<proto::PhaseEvent>(&m)) return static_cast<std::uint32_t>(e->sequence());
  return fallback;  // SessionInfo has none: its count on the channel
}

}  // namespace

McapWriteSummary McapSession::write(const SessionFile& file, const std::vector<std::string>& sessions, const std::string& out) {
  const ClockOrigin clock = clockOrigin(file);
  McapWriter writer(out, McapWriter::Options{});
  const std::string descriptors = stream::WireSchema::descriptorSet();
  std::map<std::string, std::uint16_t> schema_ids;  // kind -> schema
  std::map<std::string, std::uint16_t, std::less<>> channel_ids;  // topic -> channel
  std::map<std::uint16_t, std::uint32_t> info_counts;
  McapWriteSummary summary;

  std::map<std::string, std::string> meta{{"source_file", file.path()},
                                          {"created_unix_ns", std::to_string(file.createdUnixNs())},
                                          {"clock_origin_monotonic_ns", std::to_string(clock.monotonic_ns)},
                                          {"clock_origin_unix_ns", std::to_string(clock.unix_ns)},
                                          {"wire_schema", std::to_string(stream::WireCodec::kMajor) + "." +
                                                              std::to_string(stream::WireCodec::kMinor)}};
  if (!clock.recorder_info.empty()) meta["recorder_info"] = clock.recorder_info;
  writer.addMetadata(McapFormat::kSessionMetadata, meta);
  for (const auto& a : file.statistics().attachments()) {
    if (a.kind != SessionFormat::kAttachmentModel) continue;
    std::string name;
    if (const auto model = file.attachment(a.kind, &name)) {
      const std::uint64_t t = clock.toUnix(clock.monotonic_ns);
      writer.addAttachment(t, t, name, McapFormat::kModelMediaType, *model);
      ++summary.attachments;
    }
    break;
  }

  stream::WireCodec codec;
  stream::Envelope envelope;
  file.forEach(SessionFile::kFirstRecord, [&](const RecordView& r) {
    if (r.type != RecordType::Message) return true;
    std::string_view topic, payload;
    if (!SessionFile::splitMessage(r.body, topic, payload) || codec.decode(topic, payload, envelope) != stream::DecodeStatus::Ok)
      return true;
    if (!sessions.empty() && std::find(sessions.begin(), sessions.end(), envelope.topic.session) == sessions.end())
      return true;
    auto channel = channel_ids.find(topic);
    if (channel == channel_ids.end()) {
      const std::string kind(stream::Topic::kindName(envelope.topic.kind));
      auto schema = schema_ids.find(kind);
      if (schema == schema_ids.end())
        schema = schema_ids.emplace(kind, writer.addSchema(stream::WireSchema::messageName(kind), "protobuf", descriptors)).first;
      const std::uint16_t id =
          writer.addChannel(schema->second, topic, "protobuf", {{"session", envelope.topic.session}, {"kind", kind}});
      channel = channel_ids.emplace(std::string(topic), id).first;
    }
    const std::uint64_t log_time = clock.toUnix(r.receive_ns);
    const std::int64_t published = publishedNs(envelope.message);
    const bool same_host = published > 0 && published <= r.receive_ns && r.receive_ns - published < kSameHostWindowNs;
    const std::uint64_t publish_time = same_host ? clock.toUnix(published) : log_time;
    writer.addMessage(channel->second, wireSequence(envelope.message, info_counts[channel->second]++), log_time, publish_time,
                      payload);
    return true;
  });
  writer.finish();
  summary.messages = writer.messages();
  summary.channels = static_cast<std::uint32_t>(channel_ids.size());
  summary.chunks = writer.chunks();
  return summary;
}

std::unique_ptr<SessionFile> McapSession::open(const std::string& path, McapOpenSummary* summary) {
  const McapReader mcap(path);
  McapOpenSummary counts;
  // Receive times: the recorded monotonic ones again when the file says how it mapped them.
  std::int64_t origin_monotonic = 0, origin_unix = 0;
  std::string recorder_info;
  for (const auto& m : mcap.metadata()) {
    if (m.name != McapFormat::kSessionMetadata) continue;
    try {
      origin_monotonic = std::stoll(m.values.at("clock_origin_monotonic_ns"));
      origin_unix = std::stoll(m.values.at("clock_origin_unix_ns"));
    } catch (const std::exception&) {
      origin_monotonic = origin_unix = 0;
    }
    if (auto it = m.values.find("recorder_info"); it != m.values.end()) recorder_info = it->second;
  }
  // Closed on every path; the mapping SessionFile makes keeps the bytes.
  const base::UniqueFd fd(::memfd_create("aspace-mcap-session", MFD_CLOEXEC));
  if (!fd.valid()) throw SessionError(path, std::string("cannot make an in-memory session: ") + std::strerror(errno));
  const std::string image = "/proc/self/fd/" + std::to_string(fd.get());
  {
    SessionWriter writer(image, WriterOptions{true, false});
    const std::int64_t first = mcap.messages().empty() ? 0
                                                        : static_cast<std::int64_t>(mcap.messages().front().log_time_ns) -
                                                              origin_unix + origin_monotonic;
    writer.appendRecorderInfo(first, recorder_info.empty() ? nlohmann::json{{"converted_from", path}}.dump() : recorder_info);
    for (const auto& a : mcap.attachments())
      if (a.media_type == McapFormat::kModelMediaType)
        writer.appendAttachment(first, SessionFormat::kAttachmentModel, a.name, a.data);
    stream::WireCodec codec;
    stream::Envelope envelope;
    for (const auto& m : mcap.messages()) {
      const McapChannel& c = mcap.channels().at(m.channel);
      const auto topic = stream::Topic::parse(c.topic);
      const auto schema = mcap.schemas().find(c.schema);
      if (!topic || c.message_encoding != "protobuf" || schema == mcap.schemas().end() ||
          schema->second.name != stream::WireSchema::messageName(stream::Topic::kindName(topic->kind)) ||
          codec.decode(c.topic, m.data, envelope) != stream::DecodeStatus::Ok) {
        ++counts.skipped;
        continue;
      }
      const std::int64_t receive_ns = static_cast<std::int64_t>(m.log_time_ns) - origin_unix + origin_monotonic;
      writer.appendMessage(receive_ns, c.topic, m.data, envelope);
      ++counts.messages;
    }
    writer.close();
  }
  auto file = std::make_unique<SessionFile>(image, path);
  if (summary) *summary = counts;
  return file;
}

std::unique_ptr<SessionFile> openRecording(const std::string& path, std::vector<std::string>* notes) {
  if (!McapReader::isMcap(path)) return std::make_unique<SessionFile>(path);
  McapOpenSummary summary;
  auto file = McapSession::open(path, &summary);
  if (notes && summary.skipped > 0)
    notes->push_back(std::to_string(summary.skipped) + " MCAP messages are not aspace wire messages and were skipped");
  return file;
}

}  // namespace aspace::replay

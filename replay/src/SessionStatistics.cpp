#include "aspace/replay/SessionStatistics.h"

#include <nlohmann/json.hpp>
#include <stdexcept>

namespace aspace::replay {

namespace {
SessionCounts& countsFor(std::map<std::string, SessionCounts>& sessions, const std::string& name) {
  auto it = sessions.find(name);
  if (it == sessions.end()) {
    it = sessions.emplace(name, SessionCounts{}).first;
    it->second.name = name;
  }
  return it->second;
}
}  // namespace

void SessionStatistics::observe(const stream::Envelope& message, std::int64_t receive_ns) {
  if (first_receive_ns_ == 0) first_receive_ns_ = receive_ns;
  last_receive_ns_ = receive_ns;
  SessionCounts& c = countsFor(sessions_, message.topic.session);
  if (const auto* frame = std::get_if<proto::MarkerFrame>(&message.message)) {
    if (c.frames == 0) {
      c.first_receive_ns = receive_ns;
      c.first_time_s = frame->time_s();
    }
    ++c.frames;
    c.last_receive_ns = receive_ns;
    c.last_time_s = frame->time_s();
    const auto seen = frame_sequences_.observe(c.name, frame->epoch(), frame->sequence());
    if (seen.verdict == stream::SequenceVerdict::Gap) {
      ++c.gaps;
      c.frames_lost += seen.lost;
    } else if (seen.verdict == stream::SequenceVerdict::Restart) {
      ++c.restarts;
    } else if (seen.verdict == stream::SequenceVerdict::Stale) {
      ++c.stale;
    } else if (seen.verdict == stream::SequenceVerdict::Suspect) {
      ++c.suspect;
    } else if (seen.verdict == stream::SequenceVerdict::Rival) {
      ++c.rival;
    }
  } else if (std::holds_alternative<proto::PhaseState>(message.message)) {
    ++c.phase_states;
  } else if (const auto* event = std::get_if<proto::PhaseEvent>(&message.message)) {
    ++c.events;
    if (event->has_keyframe()) ++c.keyframe_events;
    if (event->has_stride()) ++c.stride_events;
  } else if (const auto* info = std::get_if<proto::SessionInfo>(&message.message)) {
    ++c.session_infos;
    c.rate_hz = info->rate_hz();
    c.markers = static_cast<std::uint32_t>(info->labels_size());
  }
}

std::uint64_t SessionStatistics::totalFrames() const {
  std::uint64_t n = 0;
  for (const auto& [name, c] : sessions_) n += c.frames;
  return n;
}

void SessionStatistics::toJson(nlohmann::json& out) const {
  out["records"] = records_;
  out["record_bytes"] = record_bytes_;
  if (corrupt_records_ > 0) {  // only a repaired file has them: clean recordings keep their summary
    out["corrupt_records"] = corrupt_records_;
    out["corrupt_bytes"] = corrupt_bytes_;
  }
  out["first_receive_ns"] = first_receive_ns_;
  out["last_receive_ns"] = last_receive_ns_;
  nlohmann::json sessions = nlohmann::json::array();
  for (const auto& [name, c] : sessions_) {
    sessions.push_back({{"name", c.name},
                        {"frames", c.frames},
                        {"phase_states", c.phase_states},
                        {"events", c.events},
                        {"keyframe_events", c.keyframe_events},
                        {"stride_events", c.stride_events},
                        {"session_infos", c.session_infos},
                        {"gaps", c.gaps},
                        {"frames_lost", c.frames_lost},
                        {"stale", c.stale},
                        {"restarts", c.restarts},
                        {"suspect", c.suspect},
                        {"rival", c.rival},
                        {"first_receive_ns", c.first_receive_ns},
                        {"last_receive_ns", c.last_receive_ns},
                        {"first_time_s", c.first_time_s},
                        {"last_time_s", c.last_time_s},
                        {"duration_s", c.durationS()},
                        {"rate_hz", c.rate_hz},
                        {"markers", c.markers}});
  }
  out["sessions"] = std::move(sessions);
  nlohmann::json attachments = nlohmann::json::array();
  for (const auto& a : attachments_)
    attachments.push_back({{"kind", a.kind}, {"name", a.name}, {"offset", a.offset}, {"size", a.size}});
  out["attachments"] = std::move(attachments);
}

SessionStatistics SessionStatistics::fromJson(const nlohmann::json& in) {
  SessionStatistics s;
  try {
    s.records_ = in.at("records").get<std::uint64_t>();
    s.record_bytes_ = in.at("record_bytes").get<std::uint64_t>();
    s.corrupt_records_ = in.value("corrupt_records", std::uint64_t{0});
    s.corrupt_bytes_ = in.value("corrupt_bytes", std::uint64_t{0});
    s.first_receive_ns_ = in.at("first_receive_ns").get<std::int64_t>();
    s.last_receive_ns_ = in.at("last_receive_ns").get<std::int64_t>();
    for (const auto& j : in.at("sessions")) {
      SessionCounts c;
      c.name = j.at("name").get<std::string>();
      c.frames = j.at("frames").get<std::uint64_t>();
      c.phase_states = j.at("phase_states").get<std::uint64_t>();
      c.events = j.at("events").get<std::uint64_t>();
      c.keyframe_events = j.at("keyframe_events").get<std::uint64_t>();
      c.stride_events = j.at("stride_events").get<std::uint64_t>();
      c.session_infos = j.at("session_infos").get<std::uint64_t>();
      c.gaps = j.at("gaps").get<std::uint64_t>();
      c.frames_lost = j.at("frames_lost").get<std::uint64_t>();
      c.stale = j.at("stale").get<std::uint64_t>();
      c.restarts = j.at("restarts").get<std::uint64_t>();
      c.suspect = j.value("suspect", std::uint64_t{0});  // absent in files recorded before these counters
      c.rival = j.value("rival", std::uint64_t{0});
      c.first_receive_ns = j.at("first_receive_ns").get<std::int64_t>();
      c.last_receive_ns = j.at("last_receive_ns").get<std::int64_t>();
      c.first_time_s = j.at("first_time_s").get<double>();
      c.last_time_s = j.at("last_time_s").get<double>();
      c.rate_hz = j.at("rate_hz").get<double>();
      c.markers = j.at("markers").get<std::uint32_t>();
      s.sessions_.emplace(c.name, c);
    }
    for (const auto& j : in.at("attachments"))
      s.attachments_.push_back({j.at("kind").get<std::uint8_t>(), j.at("name").get<std::string>(),
                                j.at("offset").get<std::uint64_t>(), j.at("size").get<std::uint64_t>()});
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("summary record: ") + e.what());
  }
  return s;
}

}  // namespace aspace::replay

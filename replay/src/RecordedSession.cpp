#include "aspace/replay/RecordedSession.h"

#include <algorithm>
#include <stdexcept>

#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::replay {

namespace {
// An output arrives after its frame (the recorder may see it up to this much earlier when the two
// come over different sockets) and not long after it: later ones belong to another run.
constexpr std::int64_t kEarlyNs = 1'000'000'000;
constexpr std::int64_t kLateNs = 30'000'000'000;
}  // namespace

RecordedSession::RecordedSession(const SessionFile& file, const std::string& session) : file_(file.path()), name_(session) {
  std::vector<std::pair<proto::SessionInfo, std::uint64_t>> infos;  // with their epochs
  std::vector<std::int64_t> event_hint;  // 1.0 events: frame_sequence of the last phase state of their frame, or -1
  const std::uint64_t epoch = collect(file, infos, event_hint);
  if (frames_.empty()) throw std::invalid_argument(file_ + ": no frames of session '" + session + "' recorded");
  auto info = std::find_if(infos.begin(), infos.end(), [&](const auto& i) { return i.second == epoch; });
  if (info == infos.end()) info = infos.begin();
  if (info == infos.end())
    throw std::invalid_argument(file_ + ": session '" + session + "' has frames but no SessionInfo (labels unknown)");
  info_ = info->first;
  if (!(info_.rate_hz() > 0))
    throw std::invalid_argument(file_ + ": session '" + session + "' SessionInfo rate " + std::to_string(info_.rate_hz()) +
                                " Hz, expected a positive rate");
  for (std::size_t i = 0; i < frames_.size(); ++i) {
    const std::uint32_t p = frames_[i].message.pass();
    if (passes_.empty() || passes_.back().pass != p) passes_.push_back({p, i, i});
    else passes_.back().last = i;
  }
  matchOutputs(event_hint);
}

std::uint64_t RecordedSession::collect(const SessionFile& file, std::vector<std::pair<proto::SessionInfo, std::uint64_t>>& infos,
                                       std::vector<std::int64_t>& event_hint) {
  // The first publisher run, judged as a live receiver judges it (stream::SequenceTracker): a later
  // run is another trial; stale, suspect (an implausible jump) and rival frames are not rows.
  stream::SequenceStats sequence;
  std::uint64_t epoch = 0;
  stream::WireCodec codec;
  stream::Envelope m;
  file.forEach(SessionFile::kFirstRecord, [&](const RecordView& r) {
    if (r.type != RecordType::Message) return true;
    std::string_view topic, payload;
    if (!SessionFile::splitMessage(r.body, topic, payload) || codec.decode(topic, payload, m) != stream::DecodeStatus::Ok ||
        m.topic.session != name_)
      return true;
    if (auto* f = std::get_if<proto::MarkerFrame>(&m.message)) {
      const auto seen = stream::SequenceTracker::observe(sequence, f->epoch(), f->sequence());
      if (seen.verdict == stream::SequenceVerdict::First) epoch = f->epoch();
      if (seen.verdict == stream::SequenceVerdict::Restart && f->epoch() == epoch) {
        skipped_ += frames_.size();  // re-based within the run: what came before was a wrong number
        frames_.clear();
        frames_.push_back({std::move(*f), r.receive_ns});
        return true;
      }
      if (seen.verdict == stream::SequenceVerdict::Suspect) ++skipped_;
      const bool accepted = seen.verdict == stream::SequenceVerdict::First ||
                            seen.verdict == stream::SequenceVerdict::InOrder || seen.verdict == stream::SequenceVerdict::Gap;
      if (!accepted || f->epoch() != epoch) return true;
      frames_.push_back({std::move(*f), r.receive_ns});
    } else if (auto* i = std::get_if<proto::SessionInfo>(&m.message)) {
      infos.emplace_back(*i, i->epoch());
    } else if (auto* p = std::get_if<proto::PhaseState>(&m.message)) {
      phases_.push_back({std::move(*p), r.receive_ns, npos});
    } else if (auto* e = std::get_if<proto::PhaseEvent>(&m.message)) {
      event_hint.push_back(eventHint(*e));
      events_.push_back({std::move(*e), r.receive_ns, npos});
    }
    return true;
  });
  return epoch;
}

std::int64_t RecordedSession::eventHint(const proto::PhaseEvent& e) const {
  if (e.schema().minor() >= stream::WireCodec::kMinorWithPass) return -1;
  for (std::size_t k = phases_.size(), seen = 0; k-- > 0 && seen < 64; ++seen)
    if (phases_[k].message.frame() == e.frame()) return static_cast<std::int64_t>(phases_[k].message.frame_sequence());
  return -1;
}

void RecordedSession::matchOutputs(const std::vector<std::int64_t>& event_hint) {
  auto near = [&](std::size_t k, std::int64_t receive_ns) {
    return k != npos && receive_ns >= frames_[k].receive_ns - kEarlyNs && receive_ns <= frames_[k].receive_ns + kLateNs;
  };
  for (auto& p : phases_) {
    const std::size_t k = frameBySequence(p.message.frame_sequence());
    if (near(k, p.receive_ns) && frames_[k].message.frame() == p.message.frame()) p.frame = k;
  }
  for (std::size_t j = 0; j < events_.size(); ++j) {
    Event& e = events_[j];
    const std::size_t k = eventFrame(e, event_hint[j]);
    if (near(k, e.receive_ns) && frames_[k].message.frame() == e.message.frame()) e.frame = k;
  }
}

std::size_t RecordedSession::eventFrame(const Event& e, std::int64_t hint) const {
  if (e.message.schema().minor() >= stream::WireCodec::kMinorWithPass) return frameBySequence(e.message.frame_sequence());
  if (hint >= 0) return frameBySequence(static_cast<std::uint64_t>(hint));
  // Published without phase states: the latest frame of that number recorded before it arrived.
  for (std::size_t i = frames_.size(); i-- > 0;)
    if (frames_[i].message.frame() == e.message.frame() && frames_[i].receive_ns <= e.receive_ns + kEarlyNs) return i;
  return npos;
}

const RecordedSession::Pass& RecordedSession::pass(std::uint32_t pass) const {
  for (const Pass& p : passes_)
    if (p.pass == pass) return p;
  std::string list;
  for (const Pass& p : passes_) list += (list.empty() ? "" : ", ") + std::to_string(p.pass);
  throw std::invalid_argument(file_ + ": session '" + name_ + "' has no pass " + std::to_string(pass) +
                              " (recorded: " + list + ")");
}

std::size_t RecordedSession::frameBySequence(std::uint64_t sequence) const {
  const auto it = std::lower_bound(frames_.begin(), frames_.end(), sequence,
                                   [](const Frame& f, std::uint64_t s) { return f.message.sequence() < s; });
  return it != frames_.end() && it->message.sequence() == sequence ? static_cast<std::size_t>(it - frames_.begin()) : npos;
}

std::size_t RecordedSession::rowCount(const Pass& pass, std::size_t max_rows) const {
  // Unsigned difference of increasing numbers: no overflow whatever the numbers are.
  const std::uint64_t span = frames_[pass.last].message.sequence() - frames_[pass.first].message.sequence();
  if (span >= max_rows)
    throw std::invalid_argument(file_ + ": session '" + name_ + "' pass " + std::to_string(pass.pass) + " spans " +
                                std::to_string(span) + " + 1 frames by sequence number, more than the " +
                                std::to_string(max_rows) + " exportable");
  return static_cast<std::size_t>(span) + 1;
}

double RecordedSession::clockOffset(const Pass& pass) const {
  const proto::MarkerFrame& f = frames_[pass.first].message;
  return f.time_s() - f.frame() / rate();
}

}  // namespace aspace::replay

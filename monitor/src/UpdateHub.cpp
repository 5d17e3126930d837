#include "aspace/monitor/UpdateHub.h"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <random>

#include "aspace/stream/Topic.h"

namespace aspace::monitor {

namespace {

void appendNumber(std::string& out, double x) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x, std::chars_format::general, 6);
  out.append(buffer, r.ptr);
}

void appendNumber(std::string& out, std::uint64_t x) {
  char buffer[24];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, x);
  out.append(buffer, r.ptr);
}

// A session name is [A-Za-z0-9._-] (the topic rule), so it needs no JSON escaping.
void appendName(std::string& out, const std::string& name) {
  out += '"';
  out += name;
  out += '"';
}

}  // namespace

std::shared_ptr<UpdateHub::Client> UpdateHub::open() {
  static std::mt19937_64 random{std::random_device{}()};
  std::lock_guard lock(mutex_);
  if (stopped_ || static_cast<int>(clients_.size()) >= max_clients_) {
    ++counters_.rejected;
    return nullptr;
  }
  auto client = std::make_shared<Client>();
  // Random ids: a page left over from an earlier server run cannot name a new connection.
  do {
    client->id_ = random() >> 11;  // fits a JavaScript number exactly
  } while (client->id_ == 0 || std::any_of(clients_.begin(), clients_.end(), [&](auto& c) { return c->id_ == client->id_; }));
  clients_.push_back(client);
  ++counters_.accepted;
  counters_.connected = clients_.size();
  return client;
}

void UpdateHub::close(Client& client, CloseReason reason) {
  std::lock_guard lock(mutex_);
  if (!client.open_) return;
  client.open_ = false;
  ++(reason == CloseReason::Stalled ? counters_.dropped_stalled : counters_.closed);
  counters_.coalesced += client.coalesced_;
  counters_.events_dropped += client.events_dropped_;
  counters_.trail_dropped += client.trail_dropped_;
  std::erase_if(clients_, [&](auto& c) { return c.get() == &client; });
  counters_.connected = clients_.size();
}

bool UpdateHub::setWatch(std::uint64_t client_id, std::vector<std::string> sessions) {
  std::lock_guard lock(mutex_);
  ++counters_.watch_requests;
  if (static_cast<int>(sessions.size()) > max_watch_) return false;
  for (auto& c : clients_) {
    if (c->id_ != client_id) continue;
    c->watch_ = std::set<std::string, std::less<>>(std::make_move_iterator(sessions.begin()),
                                                   std::make_move_iterator(sessions.end()));
    return true;
  }
  return false;
}

std::set<std::string, std::less<>> UpdateHub::watched() const {
  std::lock_guard lock(mutex_);
  std::set<std::string, std::less<>> out;
  for (const auto& c : clients_) out.insert(c->watch_.begin(), c->watch_.end());
  return out;
}

void UpdateHub::publish(std::shared_ptr<const BoardSnapshot> snapshot) {
  {
    std::lock_guard lock(mutex_);
    latest_ = std::move(snapshot);
  }
  changed_.notify_all();
}

std::shared_ptr<const BoardSnapshot> UpdateHub::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

void UpdateHub::stop() {
  {
    std::lock_guard lock(mutex_);
    stopped_ = true;
  }
  changed_.notify_all();
}

void UpdateHub::countBadMessage() {
  std::lock_guard lock(mutex_);
  ++counters_.bad_messages;
}

HubCounters UpdateHub::counters() const {
  std::lock_guard lock(mutex_);
  HubCounters c = counters_;
  for (const auto& client : clients_) {  // open connections' running totals too
    c.coalesced += client->coalesced_;
    c.events_dropped += client->events_dropped_;
    c.trail_dropped += client->trail_dropped_;
  }
  return c;
}

bool UpdateHub::next(Client& client, int timeout_ms, std::string& out) {
  std::shared_ptr<const BoardSnapshot> snapshot;
  std::set<std::string, std::less<>> watch;
  {
    std::unique_lock lock(mutex_);
    const bool ready = changed_.wait_for(lock, std::chrono::milliseconds(timeout_ms), [&] {
      return stopped_ || !client.open_ || (latest_ && latest_->tick > client.last_tick_);
    });
    if (!ready || stopped_ || !client.open_) return false;
    snapshot = latest_;
    watch = client.watch_;
    ++counters_.updates;
    if (client.last_tick_ > 0 && snapshot->tick > client.last_tick_ + 1) client.coalesced_ += snapshot->tick - client.last_tick_ - 1;
    client.last_tick_ = snapshot->tick;
  }
  // Composed outside the lock, from the immutable snapshot only.
  client.cursors_.resize(snapshot->sessions.size());
  for (std::size_t i = 0; i < client.cursors_.size(); ++i) {
    auto& cursor = client.cursors_[i];
    const bool watching = watch.contains(*snapshot->sessions[i].name);
    if (watching && !cursor.watching) cursor.detail = cursor.event = cursor.trail = cursor.labels = 0;  // newly opened: send history
    cursor.watching = watching;
  }
  compose(client, *snapshot, out);
  std::lock_guard lock(mutex_);
  return client.open_;
}

void UpdateHub::compose(Client& client, const BoardSnapshot& snapshot, std::string& out) {
  out.clear();
  out += "\"tick\":";
  appendNumber(out, snapshot.tick);
  out += ",\"sessions\":";
  appendNumber(out, static_cast<std::uint64_t>(snapshot.sessions.size()));
  out += ",\"rows\":[";
  composeRows(client, snapshot, out);
  out += "],\"details\":[";
  std::vector<const EventEntry*> events;
  composeDetails(client, snapshot, out, events);
  // Marker labels, once per label set per page (a detail's dropout is in label order).
  out += "],\"labels\":{";
  composeLabels(client, snapshot, out);
  out += '}';
  std::sort(events.begin(), events.end(), [](auto* a, auto* b) { return a->seq < b->seq; });
  out += ",\"events\":[";
  for (std::size_t k = 0; k < events.size(); ++k) {
    if (k) out += ',';
    out += *events[k]->json;
  }
  out += "],\"trails\":{";
  composeTrails(client, snapshot, out);
  out += "},\"client\":";
  composeClient(client, snapshot, out);
  if (snapshot.stats) {
    out += ",\"stats\":";
    out += *snapshot.stats;
  }
}

void UpdateHub::composeRows(Client& client, const BoardSnapshot& snapshot, std::string& out) {
  bool first = true;
  for (std::size_t i = 0; i < snapshot.sessions.size(); ++i) {
    const SessionSlice& slice = snapshot.sessions[i];
    auto& cursor = client.cursors_[i];
    if (slice.row_version == cursor.row || !slice.row) continue;
    cursor.row = slice.row_version;
    if (!first) out += ',';
    first = false;
    out += *slice.row;
  }
}

// The watched sessions' changed details; their events newer than the cursor go to `events`.
void UpdateHub::composeDetails(Client& client, const BoardSnapshot& snapshot, std::string& out,
                               std::vector<const EventEntry*>& events) {
  bool first = true;
  for (std::size_t i = 0; i < snapshot.sessions.size(); ++i) {
    const SessionSlice& slice = snapshot.sessions[i];
    auto& cursor = client.cursors_[i];
    if (!cursor.watching || !slice.watched) continue;
    if (slice.detail && slice.detail_version != cursor.detail) {
      cursor.detail = slice.detail_version;
      if (!first) out += ',';
      first = false;
      out += *slice.detail;
    }
    if (!slice.events) continue;
    for (const auto& e : *slice.events) {
      if (e.number <= cursor.event) continue;
      // A jump past the cursor: those events left the ring before this connection caught up.
      if (cursor.event > 0 && e.number > cursor.event + 1) client.events_dropped_ += e.number - cursor.event - 1;
      cursor.event = e.number;
      events.push_back(&e);
    }
  }
}

void UpdateHub::composeLabels(Client& client, const BoardSnapshot& snapshot, std::string& out) {
  bool first = true;
  for (std::size_t i = 0; i < snapshot.sessions.size(); ++i) {
    const SessionSlice& slice = snapshot.sessions[i];
    auto& cursor = client.cursors_[i];
    if (!cursor.watching || !slice.watched || !slice.labels || slice.labels_version == cursor.labels) continue;
    cursor.labels = slice.labels_version;
    if (!first) out += ',';
    first = false;
    appendName(out, *slice.name);
    out += ':';
    out += *slice.labels;
  }
}

// Trajectory points newer than the connection's cursor: [seq, phase, a0, a1, a2, status].
void UpdateHub::composeTrails(Client& client, const BoardSnapshot& snapshot, std::string& out) {
  bool first = true;
  for (std::size_t i = 0; i < snapshot.sessions.size(); ++i) {
    const SessionSlice& slice = snapshot.sessions[i];
    auto& cursor = client.cursors_[i];
    if (!cursor.watching || !slice.watched || !slice.trail) continue;
    if (cursor.generation != slice.generation) {
      cursor.generation = slice.generation;
      cursor.trail = 0;
    }
    const auto& trail = *slice.trail;
    if (trail.empty() || trail.back().seq <= cursor.trail) continue;
    if (!first) out += ',';
    first = false;
    appendName(out, *slice.name);
    out += ":{\"gen\":";
    appendNumber(out, slice.generation);
    out += ",\"points\":[";
    bool first_point = true;
    for (const auto& p : trail) {
      if (p.seq <= cursor.trail) continue;
      if (cursor.trail > 0 && p.seq > cursor.trail + 1) client.trail_dropped_ += p.seq - cursor.trail - 1;
      cursor.trail = p.seq;
      if (!first_point) out += ',';
      first_point = false;
      out += '[';
      appendNumber(out, p.seq);
      out += ',';
      appendNumber(out, static_cast<double>(p.phase));
      for (float a : p.a) {
        out += ',';
        appendNumber(out, static_cast<double>(a));
      }
      out += ',';
      appendNumber(out, static_cast<std::uint64_t>(p.status));
      out += ']';
    }
    out += "]}";
  }
}

// The connection's own counters and the sessions it watches.
void UpdateHub::composeClient(const Client& client, const BoardSnapshot& snapshot, std::string& out) {
  out += "{\"id\":";
  appendNumber(out, client.id_);
  out += ",\"coalesced\":";
  appendNumber(out, client.coalesced_);
  out += ",\"events_dropped\":";
  appendNumber(out, client.events_dropped_);
  out += ",\"trail_dropped\":";
  appendNumber(out, client.trail_dropped_);
  out += ",\"watching\":[";
  bool first = true;
  for (std::size_t i = 0; i < snapshot.sessions.size(); ++i) {
    if (!client.cursors_[i].watching) continue;
    if (!first) out += ',';
    first = false;
    appendName(out, *snapshot.sessions[i].name);
  }
  out += "]}";
}

}  // namespace aspace::monitor

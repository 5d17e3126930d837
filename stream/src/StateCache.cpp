#include "aspace/stream/StateCache.h"

#include "aspace/stream/Topic.h"

namespace aspace::stream {

void StateCache::update(std::string_view topic, std::string_view payload) {
  auto it = values_.find(topic);
  if (it == values_.end()) values_.emplace(std::string(topic), std::string(payload));
  else it->second.assign(payload.data(), payload.size());  // reuses capacity: no allocation per frame
}

std::string& StateCache::slot(std::string_view topic) {
  auto it = values_.find(topic);
  if (it == values_.end()) it = values_.emplace(std::string(topic), std::string()).first;
  return it->second;
}

void StateCache::eraseSession(std::string_view session) {
  if (!Topic::isValidSession(session)) return;  // no topic of ours can name it
  for (TopicKind kind : {TopicKind::Frames, TopicKind::Phase, TopicKind::Events, TopicKind::Session}) {
    auto it = values_.find(Topic::build(kind, session));  // exact topics: no scan of every session
    if (it != values_.end()) values_.erase(it);
  }
}

void StateCache::snapshot(std::string_view session, std::vector<std::pair<std::string, std::string>>& out) const {
  for (const auto& [topic, payload] : values_) {
    if (!session.empty()) {
      const auto slash = topic.find('/');
      if (std::string_view(topic).substr(slash + 1) != session) continue;
    }
    if (payload.empty()) continue;  // a slot not yet written: nothing was published on it
    out.emplace_back(topic, payload);
  }
}

}  // namespace aspace::stream

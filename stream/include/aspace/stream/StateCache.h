#pragma once
// StateCache: the last value published on each state topic (session/<s>, phase/<s>, frames/<s>),
// kept as the exact bytes that went out, so a late joiner's snapshot is what a subscriber would
// have received (zguide Clone / last-value cache). Events are not state and are not cached.
// A per-frame writer keeps slot(topic) (a stable reference) and assigns to it: no lookup per frame.
#include <cstddef>
#include <map>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace aspace::stream {

class StateCache {
 public:
  /// Replaces the value of `topic`.
  void update(std::string_view topic, std::string_view payload);
  /// The stored value of `topic`, created empty if absent (an empty value is not part of a
  /// snapshot). The reference stays valid until eraseSession() drops the topic; assigning to it is
  /// update() without the lookup.
  std::string& slot(std::string_view topic);
  /// Drops every topic of `session`.
  void eraseSession(std::string_view session);
  /// Appends (topic, payload) of every cached topic of `session` ("" = all sessions), in topic
  /// order (clients should not rely on the order).
  void snapshot(std::string_view session, std::vector<std::pair<std::string, std::string>>& out) const;
  std::size_t size() const { return values_.size(); }

 private:
  std::map<std::string, std::string, std::less<>> values_;
};

}  // namespace aspace::stream

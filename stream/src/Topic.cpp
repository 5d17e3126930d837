#include "aspace/stream/Topic.h"

#include <stdexcept>

namespace aspace::stream {

namespace {
constexpr std::string_view kNames[] = {"frames", "phase", "events", "session"};
}

std::string_view Topic::kindName(TopicKind kind) { return kNames[static_cast<int>(kind)]; }

bool Topic::isValidSession(std::string_view session) {
  if (session.empty() || session.size() > 64) return false;
  for (char c : session) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Topic::build(TopicKind kind, std::string_view session) {
  if (!isValidSession(session))
    throw std::invalid_argument("invalid session name '" + std::string(session) +
                                "': expected 1-64 characters of A-Z a-z 0-9 . _ -");
  std::string out(kindName(kind));
  out += '/';
  out += session;
  return out;
}

std::string Topic::str() const { return build(kind, session); }

std::string Topic::prefix(TopicKind kind, std::string_view session) {
  std::string out(kindName(kind));
  out += '/';
  out += session;
  return out;
}

std::optional<TopicView> Topic::parseView(std::string_view bytes) {
  const auto slash = bytes.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  const std::string_view kind = bytes.substr(0, slash);
  const std::string_view session = bytes.substr(slash + 1);
  if (!isValidSession(session)) return std::nullopt;
  for (int k = 0; k < 4; ++k)
    if (kind == kNames[k]) return TopicView{static_cast<TopicKind>(k), session};
  return std::nullopt;
}

std::optional<Topic> Topic::parse(std::string_view bytes) {
  const auto view = parseView(bytes);
  if (!view) return std::nullopt;
  return Topic{view->kind, std::string(view->session)};
}

}  // namespace aspace::stream

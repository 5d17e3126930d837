#pragma once
// aspace::stream — the ZeroMQ transport: topics, the [topic, payload] codec, publisher and subscriber
// sockets, sequence-gap accounting, the last-value state endpoint, pacing and clean shutdown.
// Topic: the first frame of every multipart message, "<kind>/<session>".
#include <optional>
#include <string>
#include <string_view>

namespace aspace::stream {

enum class TopicKind { Frames, Phase, Events, Session };

/// A topic's parts as views into its bytes (no copy): what a receiver needs per message.
struct TopicView {
  TopicKind kind = TopicKind::Frames;
  std::string_view session;
};

struct Topic {
  TopicKind kind = TopicKind::Frames;
  std::string session;

  /// "frames/walk1" etc. The session must be valid (see isValidSession); throws otherwise.
  std::string str() const;
  static std::string build(TopicKind kind, std::string_view session);
  /// Prefix a SUB socket subscribes to for one kind (and optionally one session). Note that ZeroMQ
  /// matches prefixes: "frames/a" also matches "frames/ab", so receivers compare the parsed session.
  static std::string prefix(TopicKind kind, std::string_view session = {});
  /// nullopt when the bytes are not "<known kind>/<valid session>".
  static std::optional<Topic> parse(std::string_view bytes);
  /// parse() without copying the session: views into `bytes`.
  static std::optional<TopicView> parseView(std::string_view bytes);
  /// 1..64 characters of [A-Za-z0-9._-]; no '/', so topics stay unambiguous.
  static bool isValidSession(std::string_view session);
  static std::string_view kindName(TopicKind kind);

  bool operator==(const Topic&) const = default;
};

}  // namespace aspace::stream

#pragma once
// ScriptedSession: a session file written message by message as the recorder would write what it
// received (each message stamped with the wire schema, a minor of the test's choosing, and a
// receive time 1 ms after the previous one), for tests of what readers make of given traffic.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "aspace/replay/SessionWriter.h"
#include "aspace/stream/WireCodec.h"

namespace aspace::replay::testing {

class ScriptedSession {
 public:
  explicit ScriptedSession(const std::string& path) : writer_(path, WriterOptions{false, false}) {}
  template <class M>
  void add(M m, const std::string& topic, std::uint32_t minor = stream::WireCodec::kMinor) {
    stream::WireCodec::stamp(m);
    m.mutable_schema()->set_minor(minor);
    const std::string payload = m.SerializeAsString();
    stream::Envelope env;
    ASSERT_EQ(codec_.decode(topic, payload, env), stream::DecodeStatus::Ok) << codec_.lastError();
    writer_.appendMessage(receive_ns_ += 1'000'000, topic, payload, env);
  }
  void close() { writer_.close(); }

 private:
  SessionWriter writer_;
  stream::WireCodec codec_;
  std::int64_t receive_ns_ = 1'000'000'000;
};

}  // namespace aspace::replay::testing

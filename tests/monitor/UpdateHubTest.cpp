// UpdateHub: a connection that falls behind is coalesced to the latest snapshot (skipped ticks
// counted, nothing queued), events that left the ring before it caught up are counted as dropped,
// a newly watched session gets its history, and the number of connections is bounded.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "aspace/monitor/UpdateHub.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using namespace aspace::monitor;
using nlohmann::json;

namespace {

SharedText text(const std::string& s) { return std::make_shared<const std::string>(s); }

/// A snapshot of one session whose row has `version`, with events numbered first..last.
std::shared_ptr<const BoardSnapshot> snapshot(std::uint64_t tick, std::uint64_t version, std::uint64_t first_event,
                                              std::uint64_t last_event, bool watched = true) {
  auto s = std::make_shared<BoardSnapshot>();
  s->tick = tick;
  SessionSlice slice;
  slice.name = text("walk");
  slice.generation = 1;
  slice.row_version = version;
  slice.row = text(R"({"session":"walk","v":)" + std::to_string(version) + "}");
  slice.watched = watched;
  slice.detail_version = version;
  slice.detail = text(R"({"session":"walk","d":)" + std::to_string(version) + "}");
  slice.labels_version = 1;
  slice.labels = text(R"(["LASI","RASI"])");
  auto events = std::make_shared<std::vector<EventEntry>>();
  for (auto n = first_event; n && n <= last_event; ++n)
    events->push_back({n, n, text(R"({"seq":)" + std::to_string(n) + "}")});
  slice.events = events;
  auto trail = std::make_shared<std::vector<TrailPoint>>();
  for (std::uint64_t k = 1; k <= version; ++k) trail->push_back({k, 0.5f, {1, 2, 3}, 2});
  slice.trail = trail;
  s->sessions.push_back(slice);
  s->stats = text(R"({"ok":1})");
  return s;
}

json update(const std::string& body) { return json::parse("{" + body + "}"); }

}  // namespace

TEST(UpdateHub, ASlowConnectionIsCoalescedToTheLatestSnapshot) {
  UpdateHub hub;
  auto client = hub.open();
  ASSERT_TRUE(client);
  ASSERT_TRUE(hub.setWatch(client->id(), {"walk"}));
  std::string body;
  hub.publish(snapshot(1, 1, 1, 3));
  ASSERT_TRUE(hub.next(*client, 100, body));
  json u = update(body);
  EXPECT_EQ(u["tick"], 1);
  ASSERT_EQ(u["rows"].size(), 1u);
  ASSERT_EQ(u["events"].size(), 3u);
  ASSERT_EQ(u["details"].size(), 1u);
  EXPECT_EQ(u["trails"]["walk"]["points"].size(), 1u);
  // Nothing new: the connection waits (and times out).
  EXPECT_FALSE(hub.next(*client, 20, body));
  // Ten ticks while the connection is busy; the ring has kept events 8..12 only.
  for (std::uint64_t t = 2; t <= 11; ++t) hub.publish(snapshot(t, t, t > 6 ? t - 3 : 1, t + 1));
  ASSERT_TRUE(hub.next(*client, 100, body));
  u = update(body);
  EXPECT_EQ(u["tick"], 11);
  EXPECT_EQ(u["rows"][0]["v"], 11);  // the latest row, once
  EXPECT_EQ(u["details"][0]["d"], 11);
  ASSERT_EQ(u["events"].size(), 5u);  // 8..12
  EXPECT_EQ(u["events"][0]["seq"], 8);
  EXPECT_EQ(u["client"]["coalesced"], 9);         // ticks 2..10 never sent
  EXPECT_EQ(u["client"]["events_dropped"], 4);    // 4..7 left the ring before this connection caught up
  EXPECT_EQ(u["trails"]["walk"]["points"].size(), 10u);  // points 2..11, none lost
  EXPECT_EQ(u["client"]["trail_dropped"], 0);
  EXPECT_EQ(u["stats"]["ok"], 1);
  const HubCounters c = hub.counters();
  EXPECT_EQ(c.coalesced, 9u);
  EXPECT_EQ(c.events_dropped, 4u);
}

TEST(UpdateHub, UnwatchedSessionsSendRowsOnlyAndAWatchResendsHistory) {
  UpdateHub hub;
  auto client = hub.open();
  std::string body;
  hub.publish(snapshot(1, 1, 1, 2));
  ASSERT_TRUE(hub.next(*client, 100, body));
  json u = update(body);
  EXPECT_EQ(u["rows"].size(), 1u);
  EXPECT_EQ(u["details"].size(), 0u);
  EXPECT_EQ(u["events"].size(), 0u);
  ASSERT_TRUE(hub.setWatch(client->id(), {"walk"}));
  EXPECT_EQ(hub.watched().count("walk"), 1u);
  hub.publish(snapshot(2, 1, 1, 2));
  ASSERT_TRUE(hub.next(*client, 100, body));
  u = update(body);
  EXPECT_EQ(u["rows"].size(), 0u);  // unchanged row: not sent again
  EXPECT_EQ(u["details"].size(), 1u);
  EXPECT_EQ(u["events"].size(), 2u);  // the history
  EXPECT_EQ(u["labels"]["walk"], json::array({"LASI", "RASI"}));
  EXPECT_EQ(u["client"]["watching"], json::array({"walk"}));
  hub.publish(snapshot(3, 2, 1, 2));
  ASSERT_TRUE(hub.next(*client, 100, body));
  EXPECT_TRUE(update(body)["labels"].empty());  // once per label set
}

TEST(UpdateHub, BoundsConnectionsAndWatchListsAndWakesWaitersOnStop) {
  UpdateHub hub(2, 3);
  auto a = hub.open(), b = hub.open();
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(hub.open());
  EXPECT_EQ(hub.counters().rejected, 1u);
  std::uint64_t other = 1;
  while (other == a->id() || other == b->id()) ++other;
  EXPECT_FALSE(hub.setWatch(other, {"x"}));  // no such connection
  EXPECT_FALSE(hub.setWatch(a->id(), {"a", "b", "c", "d"}));  // more than max_watch
  EXPECT_TRUE(hub.setWatch(a->id(), {"a", "b", "c"}));
  hub.close(*b, CloseReason::Stalled);
  hub.close(*b, CloseReason::Closed);  // idempotent
  EXPECT_EQ(hub.counters().dropped_stalled, 1u);
  EXPECT_EQ(hub.counters().closed, 0u);
  EXPECT_EQ(hub.counters().connected, 1u);
  EXPECT_TRUE(hub.open());  // a place is free again
  std::string body;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    hub.stop();
  });
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(hub.next(*a, 5000, body));
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(2));
  stopper.join();
}
}  // namespace ASPACE_TEST_FILE

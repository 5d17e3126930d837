#pragma once
// OnlineStage: the live middle of the pipeline. Subscribes (connects) to any number of frame
// endpoints, runs one SessionTracker per session, and publishes (binds) on phase/<s> a PhaseState
// for every frame and on events/<s> the PhaseEvents (key-frame passed, stride completed, tracking
// changed, stride summary). A state endpoint (zguide Clone / last-value pattern) answers a late
// joiner at once with the latest SessionInfo and PhaseState of every session.
//
// Sessions are created from SessionInfo (live on session/<s>, or fetched from the capture's state
// endpoint when frames of an unknown session arrive); frames that arrive before their session's
// SessionInfo are counted and dropped. Sequence gaps are counted per session and reported in
// PhaseState; the tracker coasts short gaps and re-acquires after long ones; a capture restart
// (new epoch) resets that session's tracker. Garbage and wrong-schema messages are counted and
// skipped. Bounded (docs/wire.md, "Bounds"): at most max_sessions sessions, each dropped after
// session_idle_s without input; a frame whose sequence number jumps implausibly is counted as
// suspect and dropped (it never moves the baseline); a second capture publishing the same session
// is reported once (a tracking event on events/<s> and a log line) and its frames and SessionInfos
// are counted and dropped while the first one publishes. Non-finite coordinates are missing
// samples. Single-threaded: call poll() in a loop (run() does, until ShutdownSignal).
//
// Cost per frame (docs/online.md, Capacity): one flat-table lookup of the session (StringIndex);
// the session keeps its sequence stats and its state-cache slot. Outputs of a burst of input are
// queued (up to publish_batch) and sent back to back when the input queue runs dry (under heavy
// load: within hold_us), so ZeroMQ's I/O thread is woken once per burst rather than once per
// message; each PhaseState is still stamped published_ns and serialised at the moment it is handed
// to the socket.
#include <cstdint>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>
#include <zmq.hpp>

#include "aspace/analysis/OnlineModel.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/Shard.h"
#include "aspace/analysis/SessionTracker.h"
#include "aspace/stream/StateCache.h"
#include "aspace/stream/StateServer.h"
#include "aspace/stream/StringIndex.h"
#include "aspace/stream/StringKeyHash.h"
#include "aspace/stream/Subscriber.h"

namespace aspace::stream {

struct OnlineStageOptions {
  std::vector<std::string> frame_endpoints;        ///< capture publishers to connect to
  std::vector<std::string> frame_state_endpoints;  ///< their state endpoints; empty: each frame endpoint's port + 1
  std::string publish;                             ///< endpoint to bind for phase/events/session
  std::string state;                               ///< state endpoint to bind; empty: publish port + 1; "-": none
  int hwm = 10000;
  double snapshot_retry_s = 0.2;  ///< at most one state request per this interval for unknown sessions
  int publish_batch = 64;         ///< outputs queued at most before they are sent (1: each at once)
  /// Heavy load: above this many input frames/s (all sessions; 3000 = 100 sessions at 30 Hz) the
  /// two options below apply. Below it every burst's outputs are sent as soon as it is processed.
  double heavy_load_hz = 3000;
  /// Under heavy load, drain the input at most every coalesce_us (0: never wait), so one wake-up
  /// serves many frames. Off: sleeping on a contended core oversleeps (docs/capacity.md).
  int coalesce_us = 0;
  /// Under heavy load, a burst's outputs may wait up to hold_us for the next bursts' (at most
  /// publish_batch in all) and go out together: fewer sends, fewer wake-ups of ZeroMQ's I/O thread
  /// and of every subscriber. Adds at most hold_us + 1 ms (the poll's resolution) of latency, only
  /// under heavy load; 0: never hold. At 2000 sessions it cut the stage's CPU by a quarter
  /// (docs/capacity.md §4c).
  int hold_us = 1000;
  /// Sessions tracked at most (each holds ~17 kB); a new session beyond it is refused (counted and
  /// logged) until an idle one expires.
  std::size_t max_sessions = 4096;
  /// A session without a frame or SessionInfo for this long is dropped (0: never).
  double session_idle_s = 60;
  /// Sessions of this shard only (aspace::stream::Shard): SessionInfos of others are counted and
  /// ignored, and frames/<s> is subscribed to per session of the shard, so the publisher sends
  /// this stage no other session's frames (but those whose names start with one of its own:
  /// ZeroMQ filters by prefix; counted and dropped).
  Shard shard;
  /// Where two publishers of one session, refused and expired sessions are reported (null: quiet).
  std::ostream* log = nullptr;
};

struct OnlineStageCounters {
  std::uint64_t frames_received = 0;
  std::uint64_t frames_processed = 0;
  std::uint64_t frames_without_info = 0;  ///< dropped: their session's SessionInfo had not arrived
  std::uint64_t frames_unusable = 0;      ///< dropped: session's labels cannot give the posture
  std::uint64_t frames_stale = 0;         ///< old or repeated sequence numbers
  std::uint64_t frames_lost = 0;          ///< sequence numbers skipped (all sessions)
  std::uint64_t gaps = 0;
  std::uint64_t capture_restarts = 0;
  std::uint64_t pass_resets = 0;          ///< tracker restarts because a looping file began a new pass
  std::uint64_t frames_suspect = 0;       ///< dropped: implausible sequence jump (forged or corrupt number)
  std::uint64_t frames_rival = 0;         ///< dropped: from a second publisher of the session
  std::uint64_t infos_rival = 0;          ///< SessionInfos of a second publisher, ignored
  std::uint64_t publisher_conflicts = 0;  ///< times a session was found to have two publishers
  std::uint64_t sessions = 0;             ///< sessions created
  std::uint64_t sessions_refused = 0;     ///< SessionInfos of a new session while max_sessions were held
  std::uint64_t sessions_expired = 0;     ///< dropped after session_idle_s without input
  std::uint64_t phase_published = 0;
  std::uint64_t events_published = 0;
  std::uint64_t snapshot_requests = 0;
  std::uint64_t infos_other_shard = 0;   ///< SessionInfos of sessions of other shards (ignored)
  std::uint64_t frames_other_shard = 0;  ///< frames of other shards' sessions (a prefix of ours), dropped
};

class OnlineStage {
 public:
  /// Binds publish (and state) endpoints and connects to the frame endpoints. Throws
  /// std::runtime_error naming the endpoint that cannot be bound or connected.
  OnlineStage(zmq::context_t& context, std::shared_ptr<const analysis::OnlineModel> model, OnlineStageOptions options);
  ~OnlineStage();

  /// Handles what arrives within timeout_ms (frames, session infos, state requests). Returns the
  /// number of messages handled. Under heavy load outputs may be held for a later poll (at most
  /// hold_us; the timeout is shortened to that deadline), so keep polling, or flush() before you stop.
  int poll(int timeout_ms);
  /// Sends every output still held, now.
  void flush() { flushOutputs(); }
  /// poll() until ShutdownSignal::requested(), then flush().
  void run();

  const OnlineStageCounters& counters() const { return counters_; }
  const WireCounters& wireCounters() const { return subscriber_.counters(); }
  /// Connections to capture endpoints lost (and made again) so far.
  std::uint64_t inputDisconnects() const { return subscriber_.disconnects(); }
  const PublisherCounters& publisherCounters() const { return publisher_.counters(); }
  const std::string& publishEndpoint() const { return publisher_.endpoint(); }
  std::string stateEndpoint() const { return state_ ? state_->endpoint() : std::string(); }
  std::uint64_t epoch() const { return epoch_; }
  std::size_t activeSessions() const { return sessions_.size(); }
  /// Status line per session (for logs): name, marker set, frames, strides, status.
  std::vector<std::string> sessionSummaries() const;

 private:
  struct Session;
  void handle(Envelope& envelope);
  void onSessionInfo(const proto::SessionInfo& info);
  void onFrame(const proto::MarkerFrame& frame, std::int64_t received_ns);
  // onFrame's steps: the session the frame is for (null, counted, when it cannot be tracked); its
  // sequence number judged (false: dropped); its markers copied (false: unusable); the tracker
  // restarted where a looping file starts a new pass; the PhaseState filled in.
  Session* trackedSessionOf(const proto::MarkerFrame& frame);
  bool acceptSequence(Session& s, const proto::MarkerFrame& frame);
  bool loadMarkers(Session& s, const proto::MarkerFrame& frame);
  void restartOnNewPass(Session& s, const proto::MarkerFrame& frame);
  void fillPhaseState(Session& s, const proto::MarkerFrame& frame, const analysis::PhaseEstimate& e,
                      std::int64_t received_ns, std::int64_t computed_ns);
  void requestSnapshots();
  /// Drops sessions without input for session_idle_s (flushes held outputs first).
  void expireIdle(std::int64_t now_ns);
  void note(const std::string& line);  // a line to options_.log
  void publishEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns);
  // publishEvents' parts: the stage's own tracking notes (publisher conflict, recording looped), the
  // tracker's key-frame / stride / tracking events (returns the stride index an unmeasured crossing
  // ended, -1 when none), its foot events and the stride summary. sendEvent stamps s.event and queues it.
  void publishStageNotes(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns);
  std::int64_t publishTrackerEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns);
  void publishFootEvents(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns);
  void publishStrideSummary(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns,
                            std::int64_t unmeasured_stride);
  void sendEvent(Session& s, const proto::MarkerFrame& frame, std::int64_t received_ns, double time_s);
  /// Queues the session's PhaseState, or the event just filled in, for the next flushOutputs().
  void queuePhase(Session& s);
  void queueEvent(const proto::PhaseEvent& event);
  /// Stamps published_ns, serialises and sends every queued output, in order.
  void flushOutputs();

  struct Outgoing {
    Session* session;  ///< its PhaseState, when event < 0
    int event;         ///< index in queued_events_
  };

  zmq::context_t& context_;
  std::shared_ptr<const analysis::OnlineModel> model_;
  OnlineStageOptions options_;
  Subscriber subscriber_;
  Publisher publisher_;
  std::unique_ptr<StateServer> state_;
  StateCache cache_;
  SequenceTracker sequences_;
  std::unordered_map<std::string, std::unique_ptr<Session>, StringKeyHash, std::equal_to<>> sessions_;
  StringIndex<Session> session_index_;           // the per-frame lookup into sessions_
  // Label lists already bound to a preset (key: preset name, NUL, labels joined by NUL): sessions of
  // one rig share their labels, and ranking the presets is most of a session's set-up (1000 sessions
  // joining at once held the stage ~0.4 s without it). Bounded: cleared at kBindingCacheLimit entries.
  static constexpr std::size_t kBindingCacheLimit = 256;
  std::unordered_map<std::string, analysis::MarkerSetChoice> bindings_;
  std::vector<Outgoing> outgoing_;               // capacity kept: no allocation per frame
  std::vector<proto::PhaseEvent> queued_events_;  // slots reused; events_queued_ of them in use
  std::size_t events_queued_ = 0;
  OnlineStageCounters counters_;
  std::uint64_t epoch_ = 0;
  std::int64_t last_snapshot_ns_ = 0;
  std::int64_t next_sweep_ns_ = 0;
  std::int64_t last_refusal_note_ns_ = 0;
  std::int64_t last_drain_ns_ = 0;
  std::int64_t hold_deadline_ns_ = 0;  // held outputs go out by then
  bool holding_ = false;               // outgoing_ holds outputs of an earlier poll
  std::int64_t rate_window_start_ns_ = 0;
  std::uint64_t rate_window_frames_ = 0;
  double input_rate_hz_ = 0;
  Envelope envelope_;
};

}  // namespace aspace::stream

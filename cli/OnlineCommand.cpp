// `aspace online --model MODEL --frames ENDPOINT... --publish ENDPOINT [--state ENDPOINT]`: the
// online stage (stream::OnlineStage). Connects to every capture, tracks every session, publishes
// PhaseState per frame and PhaseEvents; the state endpoint serves the latest state of every
// session at once. Stops cleanly on SIGINT / SIGTERM and prints its counters.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "Command.h"
#include "CurveOptions.h"
#include "WalkerTraining.h"
#include "aspace/model/ModelFile.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/OnlineStage.h"
#include "aspace/stream/RealtimePriority.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {
namespace {

using namespace aspace::stream;

struct OnlineCommandOptions {
  std::string model;
  OnlineStageOptions stage;
  analysis::TrackerCalibration calibration;
  double seconds = 0;  // 0 = until a signal
  double report_s = 0;
  int realtime = 0;  // SCHED_FIFO priority; 0 = the ordinary scheduler
  bool quiet = false;
  CurveOptions curve;
};

int runOnline(OnlineCommandOptions& o) {
  ShutdownSignal::install();
  const auto model = analysis::OnlineModel::fromActionModel(model::ModelFile::load(o.model), o.calibration);
  if (o.realtime > 0) RealtimePriority::apply(o.realtime);  // before the context: its I/O thread inherits it
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  if (!o.quiet) o.stage.log = &std::cerr;  // two publishers of a session, refused and expired sessions
  OnlineStage stage(context, model, o.stage);
  if (!o.quiet)
    std::cerr << "online: model " << o.model << " (m = " << model->m() << ", "
              << model->reference.keyframe_phase.size() << " key-frames), frames from " << o.stage.frame_endpoints.size()
              << " endpoint(s)" << (o.stage.shard.sharded() ? ", shard " + o.stage.shard.str() : std::string())
              << ", publishing on " << stage.publishEndpoint() << ", state on " << stage.stateEndpoint()
              << "\n";
  if (!o.quiet) {
    std::cerr << "online: outputs in bursts of up to " << o.stage.publish_batch << ", held up to " << o.stage.hold_us
              << " us above " << o.stage.heavy_load_hz << " frames/s; "
              << (o.realtime > 0 ? "SCHED_FIFO priority " + std::to_string(o.realtime) : std::string("ordinary scheduling"))
              << "\n";
    if (model->heel_peak_sd > 0 && model->right_heel_peak.known())
      std::cerr << "online: heel-peak observations on (right at " << 100 * model->right_heel_peak.phase << " %, left at "
                << 100 * model->left_heel_peak.phase << " % of the cycle, SD " << model->heel_peak_sd << ")\n";
    else
      std::cerr << "online: heel-peak observations off ("
                << (model->heel_peak_sd > 0 ? "the model predates them: train it again with this version" : "--heel-peak-sd 0")
                << "); phase from the aSpace posture alone\n";
  }
  const std::int64_t start = MonotonicClock::nowNs();
  std::int64_t last_report = start;
  while (!ShutdownSignal::requested()) {
    stage.poll(100);
    const std::int64_t now = MonotonicClock::nowNs();
    if (o.seconds > 0 && now - start > static_cast<std::int64_t>(o.seconds * 1e9)) break;
    if (o.report_s > 0 && now - last_report > static_cast<std::int64_t>(o.report_s * 1e9)) {
      last_report = now;
      for (const auto& line : stage.sessionSummaries()) std::cerr << "online: " << line << "\n";
    }
  }
  const auto& c = stage.counters();
  const auto& w = stage.wireCounters();
  nlohmann::json stats = {{"type", "online-stats"},
                          {"stopped_by_signal", ShutdownSignal::requested()},
                          {"sessions", c.sessions},
                          {"sessions_active", stage.activeSessions()},
                          {"sessions_refused", c.sessions_refused},
                          {"sessions_expired", c.sessions_expired},
                          {"frames_received", c.frames_received},
                          {"frames_processed", c.frames_processed},
                          {"frames_without_info", c.frames_without_info},
                          {"frames_unusable", c.frames_unusable},
                          {"frames_stale", c.frames_stale},
                          {"frames_suspect", c.frames_suspect},
                          {"frames_rival", c.frames_rival},
                          {"infos_rival", c.infos_rival},
                          {"publisher_conflicts", c.publisher_conflicts},
                          {"frames_lost", c.frames_lost},
                          {"gaps", c.gaps},
                          {"capture_restarts", c.capture_restarts},
                          {"pass_resets", c.pass_resets},
                          {"phase_published", c.phase_published},
                          {"events_published", c.events_published},
                          {"send_failures", stage.publisherCounters().send_failures},
                          {"subscriptions", stage.publisherCounters().distinct_subscriptions},
                          {"peer_drops", stage.publisherCounters().peer_drops},
                          {"peers_cut", stage.publisherCounters().peers_cut},
                          {"handshakes_failed", stage.publisherCounters().handshakes_failed},
                          {"curve_admitted", TransportSecurity::admitted()},
                          {"curve_refused", TransportSecurity::refused()},
                          {"garbage", w.garbage},
                          {"input_disconnects", stage.inputDisconnects()},
                          {"wrong_schema", w.wrong_schema},
                          {"shard", o.stage.shard.str()},
                          {"infos_other_shard", c.infos_other_shard},
                          {"frames_other_shard", c.frames_other_shard}};
  if (!o.quiet) {
    for (const auto& line : stage.sessionSummaries()) std::cerr << "online: " << line << "\n";
    std::cerr << "online: " << stats.dump() << "\n";
  }
  return 0;
}

std::function<int()> configureOnline(CLI::App& sub) {
  auto o = std::make_shared<OnlineCommandOptions>();
  sub.add_option("--model", o->model, "Trained model file")->required();
  sub.add_option("--frames", o->stage.frame_endpoints, "Capture endpoints to connect to")
      ->required()
      ->expected(1, -1)
      ->check(endpointCheck());
  sub.add_option("--frames-state", o->stage.frame_state_endpoints,
                 "State endpoints of the captures (default: each --frames port + 1; '-' for none)");
  sub.add_option("--publish", o->stage.publish, "Endpoint to bind for phase and events")->required()->check(endpointCheck());
  sub.add_option("--state", o->stage.state, "State endpoint to bind (default: publish port + 1; '-' for none)");
  sub.add_option("--hwm", o->stage.hwm, "High-water mark, messages per peer")->default_val(10000)->check(CLI::Range(1, 10000000));
  sub.add_option("--publish-batch", o->stage.publish_batch, "Outputs sent together at most (1: each at once)")
      ->default_val(o->stage.publish_batch)
      ->check(CLI::Range(1, 4096));
  sub.add_option("--hold-us", o->stage.hold_us,
                 "Under heavy load (over 3000 frames/s), outputs may wait this long for the next bursts' (0: never)")
      ->default_val(o->stage.hold_us)
      ->check(CLI::Range(0, 100000));
  sub.add_option("--realtime", o->realtime,
                 "Run under SCHED_FIFO at this priority (1-99; needs root or CAP_SYS_NICE); pin with taskset")
      ->check(CLI::Range(1, 99));
  sub.add_option("--likelihood-scale", o->calibration.likelihood_scale, "Tracker likelihood scale")->check(CLI::PositiveNumber);
  sub.add_option("--min-stride-hz", o->calibration.min_stride_hz, "Speed prior: slowest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--max-stride-hz", o->calibration.max_stride_hz, "Speed prior: fastest stride frequency")->check(CLI::PositiveNumber);
  sub.add_option("--heel-peak-sd", o->calibration.heel_peak_sd,
                 "SD (cycles) of heel-peak phase observations; 0 = posture only")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--max-sessions", o->stage.max_sessions, "Sessions tracked at most; more are refused (counted, logged)")
      ->default_val(o->stage.max_sessions)
      ->check(CLI::Range(1, 1000000));
  sub.add_option("--session-idle", o->stage.session_idle_s,
                 "Drop a session after S seconds without a frame or SessionInfo (0: never)")
      ->default_val(o->stage.session_idle_s)
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--seconds", o->seconds, "Stop after S seconds (default: run until SIGINT/SIGTERM)");
  sub.add_option_function<std::string>(
         "--shard", [o](const std::string& text) { o->stage.shard = Shard::parse(text); },
         "Track only the sessions of shard K of N (FNV-1a of the name mod N = K - 1); frames of others are not sent here")
      ->check(CLI::Validator(
          [](std::string& t) -> std::string {
            try {
              (void)Shard::parse(t);
            } catch (const std::invalid_argument& e) {
              return e.what();
            }
            return {};
          },
          "K/N"));
  sub.add_option("--report", o->report_s, "Print per-session status every S seconds");
  sub.add_flag("--quiet", o->quiet, "No status lines on stderr");
  addCurveOptions(sub, o->curve, true, true);
  return [o] { return runOnline(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(online, "online", "Track gait phase of live sessions and publish phase states and events",
                        configureOnline);

}  // namespace aspace::cli

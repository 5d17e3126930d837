// `aspace replay FILE --publish ENDPOINT`: republishes a recorded session (session file or MCAP) on the live wire contract,
// paced by the recorded receive times (stream::Pacer, as `aspace capture`). SIGUSR1 pauses/resumes.
#include <iostream>
#include <memory>

#include "Command.h"
#include "CurveOptions.h"
#include "aspace/replay/McapSession.h"
#include "aspace/replay/SessionReplayer.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {
namespace {

constexpr double kDefaultMaxWaitS = 10.0;  // --max without --wait-subscriber

struct ReplayCliOptions {
  std::string file;
  std::string publish;
  replay::ReplayOptions replay;
  std::string state;  // "" = publish port + 1 for TCP, none otherwise; "-" = none
  double wait_subscriber_s = -1.0;  // < 0: kDefaultMaxWaitS with --max, else none
  int hwm = 100000;
  bool quiet = false;
  CurveOptions curve;
};

int runReplay(ReplayCliOptions& o) {
  stream::ShutdownSignal::install();
  std::vector<std::string> notes;
  const auto opened = replay::openRecording(o.file, &notes);  // a session file, or MCAP
  replay::SessionFile& file = *opened;
  if (file.closedCleanly()) file.verify();  // every record checked first: nothing is skipped unsaid
  for (const auto& n : notes) std::cerr << "note: " << o.file << ": " << n << "\n";
  for (const auto& w : file.issues()) std::cerr << "warning: " << o.file << ": byte " << w.offset << ": " << w.what << "\n";
  if (file.corruptRecords() > 0)
    std::cerr << "warning: " << o.file << ": " << file.corruptRecords()
              << " corrupt record(s) skipped; their frames show downstream as sequence gaps\n";
  replay::SessionReplayer replayer(file, o.replay);
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  std::string state = o.state == "-" ? "" : o.state;
  if (state.empty() && o.state != "-" && stream::Endpoint::normalise(o.publish).starts_with("tcp://"))
    state = stream::Endpoint::withPortOffset(o.publish, 1);  // as `aspace capture`
  stream::StatefulPublisher bus(context, o.publish, state, stream::PublisherOptions{o.hwm, 1000});
  stream::Publisher& publisher = bus.publisher();
  // Unpaced, everything would be gone before a subscriber could join: wait for one by default.
  const double wait_s = o.wait_subscriber_s >= 0 ? o.wait_subscriber_s : o.replay.max ? kDefaultMaxWaitS : 0.0;
  if (wait_s > 0) {
    if (!o.quiet) std::cerr << "replay: waiting up to " << wait_s << " s for a subscriber on " << bus.describe() << "\n";
    if (!bus.waitForSubscriber(wait_s, [] { return stream::ShutdownSignal::requested(); }) &&
        !stream::ShutdownSignal::requested())
      std::cerr << "warning: replay: no subscriber within " << wait_s << " s; publishing anyway (nobody may receive it)\n";
  }
  if (!o.quiet)
    std::cerr << "replay: " << o.file << " -> " << bus.describe() << ", " << replayer.sessions().size() << " session(s)"
              << (o.replay.max ? ", --max" : "") << (o.replay.paused ? ", paused (SIGUSR1 resumes)" : "") << "\n";
  const std::int64_t t0 = stream::MonotonicClock::nowNs();
  const auto c = replayer.run(bus);
  const double elapsed = (stream::MonotonicClock::nowNs() - t0) * 1e-9;
  if (stream::ShutdownSignal::requested()) publisher.socket().set(zmq::sockopt::linger, 100);
  if (!o.quiet)
    std::cerr << "replay: " << (stream::ShutdownSignal::requested() ? "stopped by signal" : "finished") << ", "
              << c.frames << " frames, " << c.outputs << " outputs, " << c.passes << " pass(es) in " << elapsed
              << " s (" << (elapsed > 0 ? c.frames / elapsed : 0.0) << " frames/s), max lateness "
              << c.max_late_ns / 1000 << " us, send failures " << publisher.counters().send_failures << "\n";
  return 0;
}

std::function<int()> configureReplay(CLI::App& sub) {
  auto o = std::make_shared<ReplayCliOptions>();
  sub.add_option("file", o->file, "Session file or MCAP file (as `aspace export --mcap` writes)")->required();
  sub.add_option("--publish", o->publish, "Endpoint to bind")->required()->check(endpointCheck());
  auto* speed = sub.add_option("--speed", o->replay.speed, "Speed factor (2 = twice real time)")
                    ->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_flag("--max", o->replay.max, "No pacing: as fast as possible")->excludes(speed);
  sub.add_flag("--loop", o->replay.loop, "Start again at the end");
  sub.add_option("--start", o->replay.start_s, "Seek: seconds after the first frame")->default_val(0.0);
  sub.add_option("--start-frame", o->replay.start_frame, "Seek: first frame numbered >= N");
  sub.add_option("--start-stride", o->replay.start_stride, "Seek: the recorded start of stride N");
  sub.add_option("--duration", o->replay.duration_s, "Seconds of recording to replay (default: all)")->default_val(0.0);
  sub.add_option("--sessions", o->replay.sessions, "Sessions to replay (default: all)");
  sub.add_flag("--outputs", o->replay.outputs, "Also publish the recorded phase states and events");
  sub.add_flag("--paused", o->replay.paused, "Start paused; SIGUSR1 resumes (and pauses again)");
  sub.add_option("--state", o->state, "State (snapshot) endpoint to bind; default: publish port + 1 for TCP; '-' for none");
  sub.add_option("--wait-subscriber", o->wait_subscriber_s,
                 "Wait up to S seconds for a first subscriber (default: 10 with --max, else 0; 0 = do not wait)")
      ->check(CLI::NonNegativeNumber);
  sub.add_option("--hwm", o->hwm, "Send high-water mark (messages per subscriber)")->default_val(100000);
  sub.add_flag("--quiet", o->quiet, "No progress lines on stderr");
  addCurveOptions(sub, o->curve, true, false);
  return [o] { return runReplay(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(replay, "replay", "Republish a recorded session on the live wire contract", configureReplay);

}  // namespace aspace::cli

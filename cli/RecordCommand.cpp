// `aspace record --from ENDPOINT... --out FILE`: tees the live bus into a crash-safe session file
// (replay/SessionRecorder). SIGINT/SIGTERM close the file cleanly; errors exit with status 1.
#include <iostream>
#include <memory>

#include "Command.h"
#include "CurveOptions.h"
#include "aspace/replay/SessionRecorder.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"

namespace aspace::cli {
namespace {

struct RecordOptions {
  replay::RecorderOptions recorder;
  std::string out;
  double duration_s = 0.0;
  bool quiet = false;
  CurveOptions curve;
};

int runRecord(RecordOptions& o) {
  stream::ShutdownSignal::install();
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  replay::SessionRecorder recorder(context, o.out, o.recorder);
  if (!o.quiet)
    std::cerr << "record: writing " << o.out << " from " << o.recorder.endpoints.size()
              << " endpoint(s), flush every " << o.recorder.flush_interval_s << " s\n";
  const std::int64_t until =
      o.duration_s > 0 ? stream::MonotonicClock::nowNs() + static_cast<std::int64_t>(o.duration_s * 1e9) : 0;
  recorder.run([&] { return until == 0 || stream::MonotonicClock::nowNs() < until; });
  const auto& c = recorder.counters();
  if (!o.quiet)
    std::cerr << "record: " << (stream::ShutdownSignal::requested() ? "stopped by signal" : "finished") << ", "
              << c.recorded << " messages recorded (" << recorder.writer().statistics().totalFrames() << " frames), "
              << c.rejected << " rejected" << (c.rejected ? " (last: " + recorder.lastRejection() + ")" : "") << ", "
              << c.filtered << " of other sessions, " << recorder.writer().bytesWritten() << " bytes, closed cleanly\n";
  return 0;
}

std::function<int()> configureRecord(CLI::App& sub) {
  auto o = std::make_shared<RecordOptions>();
  sub.add_option("--from", o->recorder.endpoints, "Publisher endpoint(s) to record")->required()->check(endpointCheck());
  sub.add_option("--out", o->out, "Session file to create")->required();
  sub.add_option("--sessions", o->recorder.sessions, "Record only these sessions (default: all)")->check(sessionCheck());
  sub.add_option("--flush-interval", o->recorder.flush_interval_s, "Seconds: the most a crash can lose")
      ->default_val(1.0)->check(CLI::Range(0.001, 3600.0));
  sub.add_option("--model", o->recorder.model_path, "Model file in use, embedded so the recording is self-contained");
  sub.add_flag("--force", o->recorder.overwrite, "Overwrite an existing file");
  sub.add_flag("!--no-sync", o->recorder.sync, "Do not fdatasync after each flush (crash-safe, not power-loss-safe)");
  sub.add_option("--duration", o->duration_s, "Stop after S seconds (default: until SIGINT/SIGTERM)")->default_val(0.0);
  sub.add_option("--hwm", o->recorder.receive_hwm, "Receive high-water mark (messages)")->default_val(100000);
  sub.add_flag("--quiet", o->quiet, "No progress lines on stderr");
  addCurveOptions(sub, o->curve, false, true);
  return [o] { return runRecord(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(record, "record", "Record the live bus into a crash-safe session file", configureRecord);

}  // namespace aspace::cli

// `aspace capture FILE... --publish ENDPOINT [--marker-set PRESET|FILE] [--source-rate HZ]
// [--subject NAME]` (or `--usb VID:PID`, or `--natnet HOST`): frame sources onto the bus. Each FILE
// (each subject of a multi-subject file) becomes one session, its marker set named in SessionInfo,
// resampled to --rate and released on an absolute schedule; a USB device or a NatNet server is one
// live session. The sources and the loop that publishes them (SessionInfo at start, every
// --info-interval seconds and on every device change, kept with the latest frame on the state
// endpoint for late joiners) live in acquisition/ and stream/CaptureLoop; this file wires them.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "Command.h"
#include "CurveOptions.h"
#include "MarkerSetOption.h"
#include "NatNetCaptureOptions.h"
#include "UsbCaptureOptions.h"
#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/ReadError.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/acquisition/usb/UsbFrameSource.h"
#include "aspace/analysis/MarkerSetCatalog.h"
#include "aspace/stream/CaptureLoop.h"
#include "aspace/stream/Endpoint.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/StatefulPublisher.h"

namespace aspace::cli {
namespace {

using namespace aspace::stream;

struct CaptureOptions {
  std::vector<std::string> files;
  std::vector<std::string> sessions;
  std::string publish;
  std::string state;
  bool no_state = false;
  double rate = 30.0;
  double speed = 1.0;
  bool loop = false;
  bool max = false;
  double wait_subscriber_s = 0.0;
  double info_interval_s = 1.0;
  int hwm = 10000;
  bool quiet = false;
  std::string marker_set;
  double source_rate = 0.0;
  std::string subject;
  CurveOptions curve;
};

/// A session id: characters outside [A-Za-z0-9._-] become '_', at most 64.
std::string sessionId(std::string id) {
  for (char& c : id)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '_';
  if (id.size() > 64) id.resize(64);
  return id.empty() ? "session" : id;
}

/// Session id from a file stem.
std::string sessionFromStem(const std::string& path) { return sessionId(std::filesystem::path(path).stem().string()); }

/// A live source whose descriptor names the marker set given on the command line (the device
/// knows its labels, not the set that reads them).
class MarkerSetNamingSource : public acquisition::FrameSource, private acquisition::FrameSink {
 public:
  MarkerSetNamingSource(std::unique_ptr<acquisition::FrameSource> inner, std::string name, std::string json)
      : inner_(std::move(inner)), name_(std::move(name)), json_(std::move(json)) {}
  Timing timing() const override { return inner_->timing(); }
  std::string name() const override { return inner_->name(); }
  PumpResult pump(acquisition::FrameSink& sink, int timeout_ms) override {
    sink_ = &sink;
    return inner_->pump(*this, timeout_ms);
  }
  acquisition::SourceCounters counters() const override { return inner_->counters(); }
  void stop() override { inner_->stop(); }

 private:
  void onDescriptor(const proto::SessionInfo& descriptor) override {
    proto::SessionInfo named = descriptor;
    named.set_marker_set(name_);
    named.set_marker_set_json(json_);
    sink_->onDescriptor(named);
  }
  void onFrame(proto::MarkerFrame& frame) override { sink_->onFrame(frame); }
  void onSourceState(proto::SourceState state, const std::string& detail) override { sink_->onSourceState(state, detail); }

  std::unique_ptr<acquisition::FrameSource> inner_;
  std::string name_, json_;
  acquisition::FrameSink* sink_ = nullptr;
};

/// The run's identity: receivers tell a restarted capture from a late frame by it.
std::uint64_t newEpoch() {
  return static_cast<std::uint64_t>(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::system_clock::now().time_since_epoch()).count());
}

std::string stateEndpoint(const CaptureOptions& o) {
  if (o.no_state) return "";
  return o.state.empty() ? Endpoint::withPortOffset(o.publish, 1) : o.state;
}

/// Binds the bus, runs the loop, reports. Sources are built first, so a file or device that cannot
/// be read fails before anything is bound.
int runCaptureLoop(const CaptureOptions& o, CaptureLoop& loop, StatefulPublisher& bus) {
  if (!o.quiet) std::cerr << "capture: publishing " << loop.size() << " session(s) on " << bus.describe() << "\n";
  const CaptureCounters c = loop.run();
  // Interrupted: do not wait for slow subscribers. Finished: let queued frames drain (linger 1 s).
  if (c.interrupted) bus.publisher().socket().set(zmq::sockopt::linger, 100);
  if (!o.quiet) {
    std::cerr << "capture: " << (c.interrupted ? "stopped by signal" : "finished") << ", " << c.frames << " frames";
    if (c.ticks > 0) std::cerr << " in " << c.ticks << " ticks";
    std::cerr << ", send failures " << bus.publisher().counters().send_failures << ", subscriptions "
              << bus.publisher().counters().subscriptions;
    if (c.ticks > 0 && !o.max) std::cerr << ", max lateness " << c.max_late_ns / 1000 << " us";
    if (bus.stateServer()) std::cerr << ", snapshots served " << bus.stateServer()->counters().snapshots;
    if (stream::TransportSecurity::serving() || bus.publisher().counters().handshakes_failed > 0)
      std::cerr << ", handshakes refused " << bus.publisher().counters().handshakes_failed << " (curve: "
                << stream::TransportSecurity::admitted() << " admitted, " << stream::TransportSecurity::refused()
                << " refused by the allow-list)";
    for (std::size_t i = 0; i < loop.size(); ++i) {
      const auto sc = loop.source(i).counters();
      if (sc.gaps + sc.errors > 0)
        std::cerr << "; " << loop.session(i).session() << ": " << sc.gaps << " source gaps (" << sc.frames_lost
                  << " frames lost), " << sc.errors << " rejected messages";
    }
    std::cerr << "\n";
  }
  return 0;
}

int runCapture(const CaptureOptions& o) {
  ShutdownSignal::install();
  if (!o.sessions.empty() && o.sessions.size() != o.files.size())
    throw UsageError("--session given " + std::to_string(o.sessions.size()) + " times for " +
                                std::to_string(o.files.size()) + " files; give one per FILE or none");
  const std::uint64_t epoch = newEpoch();
  const MarkerSetSelection selection = selectMarkerSet(o.marker_set);
  acquisition::ReadOptions read;
  read.rate_hz = o.source_rate;
  read.subject = o.subject;
  std::vector<std::unique_ptr<acquisition::FileFrameSource>> sources;
  std::vector<std::string> session_ids;
  for (std::size_t i = 0; i < o.files.size(); ++i) {
    const std::string& file = o.files[i];
    const std::vector<acquisition::Recording> parts = acquisition::readSubjects(file, read);
    const std::string base = o.sessions.empty() ? sessionFromStem(file) : o.sessions[i];
    for (const acquisition::Recording& r : parts) {
      sources.push_back(std::make_unique<acquisition::FileFrameSource>(r, o.rate));
      sources.back()->setLooping(o.loop);
      // The set travels with the session: the one given, else the preset chosen here, where every
      // marker's samples are at hand (the online stage sees labels only).
      if (selection.set) {
        sources.back()->setMarkerSet(selection.set->name(), selection.json);
      } else if (const auto c = analysis::MarkerSetCatalog::choose(r.markers, r.labelKind()); c.set) {
        sources.back()->setMarkerSet(c.set->name());
      }
      session_ids.push_back(parts.size() > 1 ? sessionId(base + "-" + r.subject) : base);
      if (!o.quiet)
        for (const auto& w : r.warnings) std::cerr << "capture: warning: " << file << ": " << w << "\n";
    }
  }
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  StatefulPublisher bus(context, o.publish, stateEndpoint(o), PublisherOptions{o.hwm, 1000});
  CaptureLoopOptions lo;
  lo.rate_hz = o.rate, lo.speed = o.speed, lo.max = o.max;
  lo.info_interval_s = o.info_interval_s, lo.wait_subscriber_s = o.wait_subscriber_s;
  CaptureLoop loop(bus, lo, o.quiet ? nullptr : &std::cerr);
  for (std::size_t i = 0; i < sources.size(); ++i) {
    try {
      loop.add(std::move(sources[i]), session_ids[i], epoch);
    } catch (const std::invalid_argument& e) {
      throw UsageError(e.what());  // a session named twice: the command line says so
    }
  }
  return runCaptureLoop(o, loop, bus);
}

// A live source (USB device, NatNet server) is one session of its own; FILEs and several
// --session names are refused with what was given.
void checkOneLiveSession(const CaptureOptions& o, const std::string& option, const std::string& value, const char* what) {
  if (!o.files.empty())
    throw UsageError("capture: give either FILEs or " + option + ", not both (got " + std::to_string(o.files.size()) +
                                " file(s) and " + option + " " + value + ")");
  if (o.sessions.size() > 1)
    throw UsageError("capture " + option + ": one " + what + " is one session; --session given " +
                                std::to_string(o.sessions.size()) + " times");
}

int runLiveCapture(const CaptureOptions& o, std::unique_ptr<acquisition::FrameSource> source, const std::string& session,
                   const std::string& description) {
  zmq::context_t context(1);
  const auto security = applyCurveOptions(&context, o.curve, o.quiet ? nullptr : &std::cerr);
  StatefulPublisher bus(context, o.publish, stateEndpoint(o), PublisherOptions{o.hwm, 1000});
  CaptureLoopOptions lo;
  lo.info_interval_s = o.info_interval_s, lo.wait_subscriber_s = o.wait_subscriber_s;
  CaptureLoop loop(bus, lo, o.quiet ? nullptr : &std::cerr);
  loop.add(std::move(source), session, newEpoch());
  if (!o.quiet) std::cerr << "capture: " << description << " as session " << session << "\n";
  return runCaptureLoop(o, loop, bus);
}

int runUsbCapture(const CaptureOptions& o, const UsbCaptureOptions& usb) {
  ShutdownSignal::install();
  checkOneLiveSession(o, "--usb", usb.device, "device");
  const auto selector = acquisition::usb::UsbDeviceSelector::parse(usb.device);
  // Opens the device now unless --wait: an absent device fails before anything is bound.
  std::unique_ptr<acquisition::FrameSource> source =
      std::make_unique<acquisition::usb::UsbFrameSource>(selector, usb.source);
  if (const MarkerSetSelection selection = selectMarkerSet(o.marker_set); selection.set)
    source = std::make_unique<MarkerSetNamingSource>(std::move(source), selection.set->name(), selection.json);
  std::string session = o.sessions.empty() ? "" : o.sessions[0];
  if (session.empty()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "usb-%04x-%04x", selector.vendor_id, selector.product_id);
    session = buf;
  }
  return runLiveCapture(o, std::move(source), session,
                        "usb " + selector.str() + " (libusb " + acquisition::usb::UsbContext::libusbVersion() +
                            ", hot-plug " + (acquisition::usb::UsbContext::hasHotplug() ? "yes" : "polling") + ")");
}

int runNatNetCapture(const CaptureOptions& o, const NatNetCaptureOptions& natnet) {
  ShutdownSignal::install();
  checkOneLiveSession(o, "--natnet", natnet.server, "server");
  std::unique_ptr<acquisition::FrameSource> source =
      std::make_unique<acquisition::natnet::NatNetFrameSource>(natnet.sourceOptions());
  const std::string name = source->name();
  if (const MarkerSetSelection selection = selectMarkerSet(o.marker_set); selection.set)
    source = std::make_unique<MarkerSetNamingSource>(std::move(source), selection.set->name(), selection.json);
  std::string session = o.sessions.empty() ? "" : o.sessions[0];
  if (session.empty()) {
    session = "natnet-" + natnet.server;
    for (char& c : session)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-')) c = '-';
  }
  return runLiveCapture(o, std::move(source), session, name);
}

std::function<int()> configureCapture(CLI::App& sub) {
  auto o = std::make_shared<CaptureOptions>();
  sub.add_option("files", o->files, "Recordings to replay (C3D, TRC, AMC, BVH); one session per file (or --usb)");
  sub.add_option("--publish", o->publish, "Endpoint to bind: PORT (loopback), tcp://ADDR:PORT, ipc://PATH")
      ->required()
      ->check(endpointCheck());
  sub.add_option("--state", o->state, "State (snapshot) endpoint to bind; default: publish port + 1");
  sub.add_flag("--no-state", o->no_state, "Do not bind a state endpoint");
  sub.add_option("--rate", o->rate, "Output frame rate in Hz")->default_val(30.0)->check(CLI::PositiveNumber);
  sub.add_option("--speed", o->speed, "Replay speed factor (2 = twice real time)")->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_flag("--loop", o->loop, "Start each file again at its end");
  sub.add_option("--session", o->sessions, "Session id per FILE (default: file stem)")->check(sessionCheck());
  sub.add_flag("--max", o->max, "No pacing: publish as fast as possible");
  sub.add_option("--wait-subscriber", o->wait_subscriber_s, "Wait up to S seconds for a first subscriber")->default_val(0.0);
  sub.add_option("--info-interval", o->info_interval_s, "Seconds between SessionInfo messages")->default_val(1.0)->check(CLI::PositiveNumber);
  sub.add_option("--hwm", o->hwm, "Send high-water mark, messages per subscriber")->default_val(10000)->check(CLI::Range(1, 10000000));
  sub.add_flag("--quiet", o->quiet, "No progress lines on stderr");
  addCurveOptions(sub, o->curve, true, false);
  sub.add_option("--marker-set", o->marker_set,
                 "Marker-set preset or JSON file, sent with each session (default: the best preset per file)");
  sub.add_option("--source-rate", o->source_rate,
                 "Frame rate of recordings whose files state none (AMC; default 120 Hz with a warning)")
      ->check(CLI::PositiveNumber);
  sub.add_option("--subject", o->subject, "Several subjects in a file: replay this one (default: one session each)");
  auto usb = std::make_shared<UsbCaptureOptions>();
  addUsbCaptureOptions(sub, *usb);
  auto natnet = std::make_shared<NatNetCaptureOptions>();
  addNatNetCaptureOptions(sub, *natnet);
  return [o, usb, natnet] {
    if (!usb->device.empty() && !natnet->server.empty())
      throw UsageError("capture: give --usb or --natnet, not both");
    if (!usb->device.empty()) return runUsbCapture(*o, *usb);
    if (!natnet->server.empty()) return runNatNetCapture(*o, *natnet);
    if (o->files.empty())
      throw UsageError("capture: give recordings to replay (FILE...), --usb VID:PID or --natnet HOST[:CMDPORT]");
    return runCapture(*o);
  };
}

}  // namespace

ASPACE_REGISTER_COMMAND(capture, "capture",
                        "Marker frames onto the bus over ZeroMQ: recordings at 30 Hz, a USB device or a NatNet server live",
                        configureCapture);

}  // namespace aspace::cli

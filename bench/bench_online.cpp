// The online stage's targets, measured side by side in one run (docs/online.md):
//  BM_SessionTrackerFrame   per-frame cost of posture + aSpace projection + phase tracking (µs),
//                           one real CMU 35 walk tracked with a model of CMU 07;
//  BM_Relay30Hz             bare two-hop ZeroMQ relay (PUB -> relay process -> SUB), 30 Hz,
//                           messages of the size of the real MarkerFrames used below;
//  BM_Pipeline30Hz          capture (this process) -> online stage (own process, one thread)
//                           -> subscriber (this process), 30 Hz, real frames; latency = arrival
//                           of PhaseState - capture_ns; ratio_p50 = p50 / relay p50 of this run;
//  BM_Capacity/N/B/P/C/H/R  N concurrent 30 Hz sessions into one online stage (its own process:
//                           main thread + ZeroMQ I/O thread; P=1 pins the whole process to one
//                           CPU and this process to the others), each session's frame at its own
//                           offset within the 33 ms tick (independent cameras are not
//                           synchronised); B = OnlineStageOptions::publish_batch (1 = each output
//                           sent at once, the behaviour before output bursts); C = coalesce_us
//                           (0 = off, the default); H = hold_us (outputs of a burst may wait that
//                           long for the next bursts' under heavy load); R = SCHED_FIFO priority
//                           of the stage process (0 = ordinary scheduling). The sender sleeps
//                           between due frames and reports its own lateness; a separate receiver
//                           thread timestamps arrivals and counts sequence gaps; the stage's
//                           counters come back through a pipe. p99 is over every PhaseState of
//                           every session; stage_p99_us is the same over published_ns -
//                           capture_ns (the stage's own share); drops = frames sent - PhaseStates
//                           received.
//  BM_ShardedCapacity/N/K  as BM_Capacity (defaults, not pinned), but the sender publishes to an
//                           `aspace proxy` (stream::BusProxy in its own process) and K online
//                           stages (own processes, `--shard k/K`) take their shares from it: N x K
//                           sessions in all, ~N per stage (split by the name hash; names of equal
//                           length, so no prefix brings in another shard's frames). K = 1 is the
//                           baseline of the same run (one stage, all sessions, behind the proxy);
//                           the target: K stages hold K x the sessions of one, within 10 %
//                           (docs/deploy.md, "Sharded stages: capacity").
//  BM_SessionTrackerRoundRobin/N  the tracker alone over N sessions taken in turn (what the stage
//                           does with N concurrent sessions: each tracker's state is cold in cache).
// The model is trained once with `aspace evaluate --train` (the same binary the tests use).
#include <arpa/inet.h>
#include <benchmark/benchmark.h>
#include <netinet/in.h>
#include <signal.h>
#include <sched.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <thread>
#include <vector>
#include <zmq.hpp>

#include "LoopbackPorts.h"
#include "RelayProcess.h"

#include "aspace/acquisition/FileFrameSource.h"
#include "aspace/acquisition/RecordingReader.h"
#include "aspace/model/ModelFile.h"
#include "aspace/stream/BusProxy.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/OnlineStage.h"
#include "aspace/stream/Pacer.h"
#include "aspace/stream/Publisher.h"
#include "aspace/stream/SequenceTracker.h"
#include "aspace/stream/Shard.h"
#include "aspace/analysis/SessionTracker.h"
#include "aspace/stream/RealtimePriority.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/Subscriber.h"

using namespace aspace;
using aspace::stream::MonotonicClock;

namespace {

const std::string kCmu = std::string(ASPACE_DATA_DIR) + "/amc/cmu/";

std::string modelPath() {
  static std::string path;
  if (!path.empty()) return path;
  path = "/tmp/aspace_bench_online_07_" + std::to_string(::getpid()) + ".aspace";
  const std::string binary = (std::filesystem::read_symlink("/proc/self/exe").parent_path() / ".." / "cli" / "aspace").string();
  std::string cmd = binary + " evaluate " + kCmu + "35_01.amc --json --save-model " + path + " --train";
  for (int i = 1; i <= 11; ++i) cmd += " " + kCmu + (i < 10 ? "07_0" : "07_") + std::to_string(i) + ".amc";
  if (std::system((cmd + " > /dev/null 2>&1").c_str()) != 0) throw std::runtime_error("training failed: " + cmd);
  return path;
}

std::shared_ptr<const analysis::OnlineModel> model() {
  static auto m = analysis::OnlineModel::fromActionModel(model::ModelFile::load(modelPath()));
  return m;
}

const acquisition::FileFrameSource& walk() {
  static acquisition::FileFrameSource src(acquisition::readRecording(kCmu + "35_01.amc"), 30.0);
  return src;
}

int freePort() { return aspace::bench::freeLoopbackPort(); }
std::string endpoint(int port) { return aspace::bench::loopbackEndpoint(port); }

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

void stopChild(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

/// What the online stage's process reports when it is stopped.
struct StageReport {
  stream::OnlineStageCounters counters;
  stream::WireCounters wire;
  stream::PublisherCounters publisher;
};

struct OnlineProcess {
  pid_t pid = -1;
  int report_fd = -1;  // read end: one report (StageReport, BusProxyCounters) after SIGTERM
};

/// Forks a child that sends one report back over a pipe: in the parent {child pid, read end}; in the
/// child {0, write end}, the child killed when this process dies.
OnlineProcess forkReporter() {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = ::fork();
  if (pid != 0) {
    ::close(fds[1]);
    return {pid, fds[0]};
  }
  ::close(fds[0]);
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  return {0, fds[1]};
}

/// Stops a forked child: its report, or zeros if it could not give one.
template <class Report>
Report stopReporter(OnlineProcess& p) {
  Report report{};
  ::kill(p.pid, SIGTERM);
  if (::read(p.report_fd, &report, sizeof report) != static_cast<ssize_t>(sizeof report)) report = Report{};
  ::close(p.report_fd);
  ::kill(p.pid, SIGKILL);  // the report is in; do not wait for lingering sockets
  int status = 0;
  ::waitpid(p.pid, &status, 0);
  return report;
}

void pinTo(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  ::sched_setaffinity(0, sizeof set, &set);
}
void pinToAllBut(int cpu) {
  cpu_set_t set;
  CPU_ZERO(&set);
  const int n = static_cast<int>(std::thread::hardware_concurrency());
  for (int c = 0; c < n; ++c)
    if (c != cpu) CPU_SET(c, &set);
  if (n > 1) ::sched_setaffinity(0, sizeof set, &set);
}
void unpin() {
  cpu_set_t set;
  CPU_ZERO(&set);
  for (int c = 0; c < static_cast<int>(std::thread::hardware_concurrency()); ++c) CPU_SET(c, &set);
  ::sched_setaffinity(0, sizeof set, &set);
}
int lastCpu() { return static_cast<int>(std::thread::hardware_concurrency()) - 1; }

/// How the benchmark runs the stage process: the stage's own options (defaults as
/// OnlineStageOptions), its CPU and its scheduling.
struct StageSettings {
  int publish_batch = stream::OnlineStageOptions{}.publish_batch;
  int coalesce_us = stream::OnlineStageOptions{}.coalesce_us;
  int hold_us = stream::OnlineStageOptions{}.hold_us;
  bool pinned = false;  ///< the stage process on the last CPU, this process on the others
  int realtime = 0;     ///< SCHED_FIFO priority of the stage process; 0 = ordinary scheduling
};

/// Forks a process running the online stage (frames from in_port, phase out on out_port). With
/// pin_cpu >= 0 the process (so its ZeroMQ I/O thread too, created after) runs on that CPU only.
/// Called before this process creates its ZeroMQ context.
OnlineProcess startOnline(int in_port, int out_port, const StageSettings& settings, int pin_cpu, stream::Shard shard = {}) {
  auto m = model();  // load before fork
  const OnlineProcess child = forkReporter();
  if (child.pid != 0) return child;
  if (pin_cpu >= 0) pinTo(pin_cpu);
  if (settings.realtime > 0) {  // the stage only: sender and receiver stay ordinary
    try {
      stream::RealtimePriority::apply(settings.realtime);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stage process: %s\n", e.what());
      ::_exit(3);
    }
  }
  stream::ShutdownSignal::install();
  StageReport report;
  {
    zmq::context_t context(1);
    stream::OnlineStageOptions o;
    o.frame_endpoints = {endpoint(in_port)};
    o.frame_state_endpoints = {"-"};
    o.publish = endpoint(out_port);
    o.state = "-";
    o.hwm = 1000000;
    o.publish_batch = settings.publish_batch;
    o.coalesce_us = settings.coalesce_us;
    o.hold_us = settings.hold_us;
    o.shard = shard;
    stream::OnlineStage stage(context, m, o);
    stage.run();
    report = {stage.counters(), stage.wireCounters(), stage.publisherCounters()};
    (void)!::write(child.report_fd, &report, sizeof report);
  }
  ::_exit(0);
}

/// Stops the stage; its report (zeros if it could not give one).
StageReport stopOnline(OnlineProcess& p) { return stopReporter<StageReport>(p); }

/// Forks a process running `aspace proxy`'s BusProxy (everything from in_port, forwarded on
/// out_port, no state endpoints); one BusProxyCounters on the pipe after SIGTERM.
OnlineProcess startProxy(int in_port, int out_port) {
  const OnlineProcess child = forkReporter();
  if (child.pid != 0) return child;
  stream::ShutdownSignal::install();
  {
    zmq::context_t context(1);
    stream::BusProxyOptions o;
    o.upstreams = {endpoint(in_port)};
    o.upstream_states = {"-"};
    o.publish = endpoint(out_port);
    o.state = "-";
    o.hwm = 1000000;
    stream::BusProxy proxy(context, o);
    while (!stream::ShutdownSignal::requested()) proxy.poll(100);
    const stream::BusProxyCounters c = proxy.counters();
    (void)!::write(child.report_fd, &c, sizeof c);
  }
  ::_exit(0);
}

stream::BusProxyCounters stopProxy(OnlineProcess& p) { return stopReporter<stream::BusProxyCounters>(p); }

/// utime + stime of every thread of process `pid`, µs (/proc/<pid>/stat, clock-tick resolution).
double processCpuUs(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(in, line);
  const auto close = line.rfind(')');
  if (close == std::string::npos) return NAN;
  std::istringstream fields(line.substr(close + 2));
  std::string field;
  double utime = 0, stime = 0;
  for (int k = 3; k <= 15 && fields >> field; ++k) {  // fields 14 and 15 (1-based) are utime, stime
    if (k == 14) utime = std::stod(field);
    if (k == 15) stime = std::stod(field);
  }
  return (utime + stime) * 1e6 / static_cast<double>(::sysconf(_SC_CLK_TCK));
}

/// A real frame of 35_01 as capture would publish it, for session `name`.
proto::MarkerFrame frameFor(const std::string& name, int k, std::uint64_t sequence) {
  proto::MarkerFrame f;
  walk().fill(k % walk().framesPerPass(), 0, f);
  f.set_session(name);
  f.set_epoch(1);
  f.set_sequence(sequence);
  return f;
}

/// Marker coordinates of every frame of the walk (what SessionTracker::process takes).
std::vector<std::vector<double>> walkCoordinates() {
  std::vector<std::vector<double>> frames;
  for (int k = 0; k < walk().framesPerPass(); ++k) {
    const auto f = frameFor("b", k, k);
    frames.emplace_back(f.xyz().begin(), f.xyz().end());
  }
  return frames;
}

double g_relay_p50 = NAN;

void BM_SessionTrackerFrame(benchmark::State& state) {
  analysis::SessionTracker tracker(model(), walk().resampled().labels, 'y', 30.0);
  const int F = walk().framesPerPass();
  const std::vector<std::vector<double>> frames = walkCoordinates();
  std::int64_t k = 0;
  for (auto _ : state) {
    // Time increases through the repeated passes, so the tracker keeps working frame after frame.
    benchmark::DoNotOptimize(tracker.process(frames[k % F].data(), k / 30.0));
    ++k;
  }
  state.counters["phase_bins"] = model()->reference.phaseBins();
  state.counters["m"] = model()->m();
}

void BM_Relay30Hz(benchmark::State& state) {
  const int a = freePort(), b = freePort();
  const pid_t relay = aspace::bench::startRelay(a, b);
  {
    zmq::context_t context(1);
    stream::Publisher pub(context, endpoint(a));
    stream::Subscriber sub(context);
    sub.subscribe("frames/");
    sub.connect(endpoint(b));
    proto::MarkerFrame f = frameFor("relay", 10, 0);
    stream::Envelope env;
    for (int t = 0; t < 500; ++t) {
      pub.publish(f);
      if (sub.receive(env, 20) == stream::ReceiveStatus::Message) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    while (sub.receive(env, 0) == stream::ReceiveStatus::Message) {
    }
    std::vector<double> lat;
    stream::Pacer pacer(30.0);
    pacer.start(MonotonicClock::nowNs() + 10'000'000);
    std::uint64_t k = 0;
    for (auto _ : state) {
      state.PauseTiming();
      pacer.sleepUntilDue(k);
      state.ResumeTiming();
      f.set_sequence(++k);
      f.set_capture_ns(MonotonicClock::nowNs());  // same fields, same size as the pipeline's frames
      pub.publish(f);
      if (sub.receive(env, 1000) != stream::ReceiveStatus::Message) {
        state.SkipWithError("relay: no message");
        break;
      }
      lat.push_back((MonotonicClock::nowNs() - std::get<proto::MarkerFrame>(env.message).capture_ns()) / 1e3);
    }
    state.counters["payload_B"] = static_cast<double>(f.ByteSizeLong());
    g_relay_p50 = percentile(lat, 0.5);
    state.counters["p50_us"] = g_relay_p50;
    state.counters["p99_us"] = percentile(lat, 0.99);
  }
  stopChild(relay);
}

/// `sessions` concurrent 30 Hz sessions, one tick per benchmark iteration. Latency (µs) = arrival
/// of a PhaseState at the receiver thread - the capture_ns the sender stamped when it sent the frame.
/// Where the frames go: straight to one stage, or through a proxy process to `stages` sharded ones.
struct Topology {
  int stages = 1;
  bool proxy = false;
};

void runPipeline(benchmark::State& state, int sessions, bool staggered, const StageSettings& settings = {},
                 const Topology topology = {}) {
  const bool pinned = settings.pinned;
  const int a = freePort(), in = topology.proxy ? freePort() : a;
  OnlineProcess proxy;
  if (topology.proxy) proxy = startProxy(a, in);
  std::vector<int> outs;
  std::vector<OnlineProcess> onlines;
  for (int k = 0; k < topology.stages; ++k) {
    outs.push_back(freePort());
    const stream::Shard shard{static_cast<unsigned>(k + 1), static_cast<unsigned>(topology.stages)};
    onlines.push_back(startOnline(in, outs.back(), settings, pinned ? lastCpu() : -1, shard));
  }
  auto stagesCpuUs = [&] {
    double us = 0;
    for (const auto& o : onlines) us += processCpuUs(o.pid);
    return us;
  };
  if (pinned) pinToAllBut(lastCpu());  // this process (sender, receiver, their I/O thread) elsewhere
  StageReport report{};
  std::uint64_t sent = 0;
  std::vector<double> lat, late, staged;  // staged: capture -> published by the stage (its own share)
  std::atomic<std::uint64_t> received{0};
  std::uint64_t receiver_lost = 0, receiver_gaps = 0;
  double stage_cpu_us = 0, wall_us = 0;
  std::uint64_t processed_in_window = 0;
  std::vector<std::uint64_t> stage_sessions;
  stream::BusProxyCounters proxy_counters{};
  double proxy_cpu_us = 0;
  {
    zmq::context_t context(1);
    stream::Publisher pub(context, endpoint(a), stream::PublisherOptions{1000000, 0});
    stream::Subscriber sub(context, stream::SubscriberOptions{1000000});
    sub.subscribe("phase/");
    for (const int out : outs) sub.connect(endpoint(out));
    std::vector<std::string> names;
    std::vector<proto::MarkerFrame> frames;
    for (int s = 0; s < sessions; ++s) {
      char name[16];
      std::snprintf(name, sizeof name, "s%05d", s);  // equal lengths: no name is a prefix of another
      names.push_back(topology.proxy ? std::string(name) : "s" + std::to_string(s));
      frames.push_back(frameFor(names.back(), 0, 0));
    }
    stream::Envelope env;
    // Session infos until every stage answers for a session of its own (all connections up). Each
    // try is a new sequence number (a repeated one would be stale and get no answer).
    std::vector<std::string> probes;
    for (int k = 1; k <= topology.stages; ++k)
      for (const auto& n : names)
        if (stream::Shard::of(n, static_cast<unsigned>(topology.stages)) == static_cast<unsigned>(k)) {
          probes.push_back(n);
          break;
        }
    std::vector<std::string> answered;
    std::uint64_t warmup = 0;
    while (warmup < 500 && answered.size() < probes.size()) {
      for (const auto& probe : probes) {  // answered ones too: their sequence numbers stay unbroken
        auto info = walk().sessionInfo(probe, true);
        info.set_epoch(1);
        pub.publish(info);
        auto f = frameFor(probe, 0, warmup);
        pub.publish(f);
      }
      ++warmup;
      if (sub.receive(env, 20) == stream::ReceiveStatus::Message) {
        const std::string got = std::get<proto::PhaseState>(env.message).session();
        if (std::find(answered.begin(), answered.end(), got) == answered.end()) answered.push_back(got);
      }
    }
    for (int s = 0; s < sessions; ++s) {
      auto info = walk().sessionInfo(names[s], true);
      info.set_epoch(1);
      pub.publish(info);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(300 + sessions / 4));
    while (sub.receive(env, 50) == stream::ReceiveStatus::Message) {
    }
    lat.reserve(static_cast<std::size_t>(state.max_iterations) * sessions + 16);
    staged.reserve(lat.capacity());
    // The receiver has its own thread, so its timestamps do not wait for the sender's loop.
    std::atomic<bool> stop{false};
    std::thread receiver([&] {
      stream::SequenceTracker phases;
      stream::Envelope in;
      while (!stop.load(std::memory_order_relaxed)) {
        if (sub.receive(in, 50) != stream::ReceiveStatus::Message) continue;
        const std::int64_t now = MonotonicClock::nowNs();
        const auto& p = std::get<proto::PhaseState>(in.message);
        lat.push_back((now - p.latency().capture_ns()) / 1e3);
        staged.push_back((p.latency().published_ns() - p.latency().capture_ns()) / 1e3);
        phases.observe(p.session(), p.epoch(), p.sequence());
        received.fetch_add(1, std::memory_order_relaxed);
      }
      receiver_lost = phases.total().lost;
      receiver_gaps = phases.total().gaps;
    });
    late.reserve(lat.capacity());
    const std::int64_t tick_ns = 33'333'333;
    const std::int64_t min_sleep_ns = 250'000;  // sender wake-ups at most every 250 µs: frames due meanwhile go together
    const std::int64_t start = MonotonicClock::nowNs() + 20'000'000;
    std::uint64_t tick = 0;
    const double cpu0 = stagesCpuUs(), proxy_cpu0 = topology.proxy ? processCpuUs(proxy.pid) : 0;
    const std::int64_t wall0 = MonotonicClock::nowNs();
    for (auto _ : state) {
      for (int s = 0; s < sessions; ++s) {
        const std::int64_t due = start + static_cast<std::int64_t>(tick) * tick_ns +
                                 (staggered ? tick_ns * s / sessions : 0);
        std::int64_t now = MonotonicClock::nowNs();
        if (now < due) {
          const std::int64_t wake = std::max(due, now + min_sleep_ns);
          const timespec ts{static_cast<time_t>(wake / 1'000'000'000), static_cast<long>(wake % 1'000'000'000)};
          ::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr);
        }
        proto::MarkerFrame& f = frames[s];
        const int k = static_cast<int>((tick + 1) % walk().framesPerPass());
        walk().fill(k, 0, f);
        f.set_sequence(warmup + tick);
        now = MonotonicClock::nowNs();
        f.set_capture_ns(now);
        late.push_back(std::max<std::int64_t>(0, now - due) / 1e3);
        if (pub.publish(f)) ++sent;
      }
      ++tick;
    }
    const std::int64_t until = MonotonicClock::nowNs() + 2'000'000'000;
    while (received.load() < sent && MonotonicClock::nowNs() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    stage_cpu_us = stagesCpuUs() - cpu0;
    if (topology.proxy) proxy_cpu_us = processCpuUs(proxy.pid) - proxy_cpu0;
    wall_us = (MonotonicClock::nowNs() - wall0) / 1e3;
    stop = true;
    receiver.join();
    for (auto& online : onlines) {  // the stages' counters, summed
      const StageReport one = stopOnline(online);
      report.counters.frames_lost += one.counters.frames_lost;
      report.counters.frames_received += one.counters.frames_received;
      report.counters.frames_processed += one.counters.frames_processed;
      report.counters.frames_other_shard += one.counters.frames_other_shard;
      stage_sessions.push_back(one.counters.sessions);
    }
    if (topology.proxy) proxy_counters = stopProxy(proxy);
    processed_in_window = report.counters.frames_processed;
  }
  if (pinned) unpin();
  const std::uint64_t got = received.load();
  const double drops = static_cast<double>(sent) - static_cast<double>(got);
  state.counters["sessions"] = sessions;
  state.counters["batch"] = settings.publish_batch;
  state.counters["pinned"] = pinned;
  state.counters["coalesce_us"] = settings.coalesce_us;
  state.counters["hold_us"] = settings.hold_us;
  state.counters["realtime"] = settings.realtime;
  state.counters["sent"] = static_cast<double>(sent);
  state.counters["drops"] = drops;
  state.counters["stage_in_lost"] = static_cast<double>(report.counters.frames_lost);
  state.counters["stage_unprocessed"] =
      static_cast<double>(report.counters.frames_received) - static_cast<double>(report.counters.frames_processed);
  state.counters["sub_lost"] = static_cast<double>(receiver_lost);
  state.counters["p50_us"] = percentile(lat, 0.5);
  state.counters["p99_us"] = percentile(lat, 0.99);
  state.counters["max_us"] = lat.empty() ? NAN : lat.back();
  state.counters["send_late_p99_us"] = percentile(late, 0.99);
  state.counters["stage_p99_us"] = percentile(staged, 0.99);
  // Whole stage process (main thread + ZeroMQ I/O thread) over the measured window, which also
  // holds the warm-up frame per session: close enough with thousands of frames per session.
  state.counters["stage_cpu_us_per_frame"] = processed_in_window ? stage_cpu_us / processed_in_window : NAN;
  state.counters["stage_cores"] = wall_us > 0 ? stage_cpu_us / wall_us : NAN;
  state.counters["ok"] = drops == 0 && receiver_lost == 0 && report.counters.frames_lost == 0 &&
                         percentile(lat, 0.99) < 5000.0;
  state.counters["sub_gaps"] = static_cast<double>(receiver_gaps);
  if (topology.proxy) {
    state.counters["stages"] = topology.stages;
    state.counters["stage_sessions_min"] = static_cast<double>(*std::min_element(stage_sessions.begin(), stage_sessions.end()));
    state.counters["stage_sessions_max"] = static_cast<double>(*std::max_element(stage_sessions.begin(), stage_sessions.end()));
    state.counters["frames_other_shard"] = static_cast<double>(report.counters.frames_other_shard);
    state.counters["proxy_upstream_lost"] = static_cast<double>(proxy_counters.upstream_lost);
    state.counters["proxy_send_failures"] = static_cast<double>(proxy_counters.send_failures);
    state.counters["proxy_cores"] = wall_us > 0 ? proxy_cpu_us / wall_us : NAN;
    state.counters["ok"] = state.counters["ok"] && proxy_counters.upstream_lost == 0 && proxy_counters.send_failures == 0;
  }
  if (sessions == 1 && std::isfinite(g_relay_p50)) state.counters["ratio_p50"] = percentile(lat, 0.5) / g_relay_p50;
}

double threadCpuUs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec / 1e3;
}

/// CPU time of the online stage's thread per frame, everything included (receive, decode,
/// sequence accounting, tracking, encode, publish, state cache), with N sessions, in-process so
/// the figure does not depend on how much of a core a loaded machine gives the stage.
void BM_OnlineStageCpuPerFrame(benchmark::State& state) {
  const int sessions = static_cast<int>(state.range(0));
  const int a = freePort(), b = freePort();
  zmq::context_t context(1);
  stream::Publisher pub(context, endpoint(a), stream::PublisherOptions{1000000, 0});
  stream::OnlineStageOptions o;
  o.frame_endpoints = {endpoint(a)};
  o.frame_state_endpoints = {"-"};
  o.publish = endpoint(b);
  o.state = "-";
  o.hwm = 1000000;
  o.publish_batch = static_cast<int>(state.range(1));
  o.hold_us = 0;  // per-frame work as the baseline binaries measured it (the hold is BM_Capacity's)
  stream::OnlineStage stage(context, model(), o);
  stream::Subscriber sub(context, stream::SubscriberOptions{1000000});
  sub.subscribe("phase/");
  sub.connect(endpoint(b));
  std::vector<proto::MarkerFrame> frames;
  for (int s = 0; s < sessions; ++s) frames.push_back(frameFor("s" + std::to_string(s), 0, 0));
  for (int t = 0; t < 200 && stage.counters().sessions < static_cast<std::uint64_t>(sessions); ++t) {
    for (int s = 0; s < sessions; ++s) {
      auto info = walk().sessionInfo(frames[s].session(), true);
      info.set_epoch(1);
      pub.publish(info);
    }
    stage.poll(20);
  }
  stream::Envelope env;
  double cpu = 0;
  std::uint64_t tick = 0, processed0 = stage.counters().frames_processed;
  for (auto _ : state) {
    ++tick;
    for (auto& f : frames) {
      walk().fill(static_cast<int>(tick % walk().framesPerPass()), 0, f);
      f.set_sequence(tick);
      f.set_capture_ns(MonotonicClock::nowNs());
      pub.publish(f);
    }
    const std::uint64_t target = processed0 + tick * sessions;
    for (int spins = 0; stage.counters().frames_processed < target && spins < 100000; ++spins) {
      const double c0 = threadCpuUs();
      stage.poll(0);
      cpu += threadCpuUs() - c0;
    }
    while (sub.receive(env, 0) == stream::ReceiveStatus::Message) {
    }
  }
  const double done = static_cast<double>(stage.counters().frames_processed - processed0);
  state.counters["sessions"] = sessions;
  state.counters["batch"] = static_cast<double>(state.range(1));
  state.counters["stage_cpu_us_per_frame"] = done > 0 ? cpu / done : NAN;
  state.counters["sessions_per_core_at_30Hz"] = done > 0 ? 1e6 / 30.0 / (cpu / done) : NAN;
  state.counters["frames_lost"] = static_cast<double>(stage.counters().frames_lost);
}

void BM_Pipeline30Hz(benchmark::State& state) { runPipeline(state, 1, false); }
void BM_Capacity(benchmark::State& state) {
  StageSettings settings;
  settings.publish_batch = static_cast<int>(state.range(1));
  settings.pinned = state.range(2) != 0;
  settings.coalesce_us = static_cast<int>(state.range(3));
  settings.hold_us = static_cast<int>(state.range(4));
  settings.realtime = static_cast<int>(state.range(5));
  runPipeline(state, static_cast<int>(state.range(0)), true, settings);
}

/// {sessions per stage, stages}: N x K sessions through one proxy to K sharded stages (defaults).
void BM_ShardedCapacity(benchmark::State& state) {
  const int stages = static_cast<int>(state.range(1));
  runPipeline(state, static_cast<int>(state.range(0)) * stages, true, StageSettings{}, Topology{stages, true});
}

void BM_SessionTrackerRoundRobin(benchmark::State& state) {
  const int sessions = static_cast<int>(state.range(0));
  std::vector<std::unique_ptr<analysis::SessionTracker>> trackers;
  for (int s = 0; s < sessions; ++s)
    trackers.push_back(std::make_unique<analysis::SessionTracker>(model(), walk().resampled().labels, 'y', 30.0));
  const int F = walk().framesPerPass();
  const std::vector<std::vector<double>> frames = walkCoordinates();
  std::int64_t tick = 0;
  int s = 0;
  for (auto _ : state) {
    // Session s at tick: every session walks the same recording, each from its own frame.
    const std::int64_t k = tick + s;
    benchmark::DoNotOptimize(trackers[s]->process(frames[k % F].data(), tick / 30.0));
    if (++s == sessions) {
      s = 0;
      ++tick;
    }
  }
  state.counters["sessions"] = sessions;
}

}  // namespace

BENCHMARK(BM_SessionTrackerFrame)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_SessionTrackerRoundRobin)->Arg(1)->Arg(100)->Arg(2000)->Iterations(300000)->Unit(benchmark::kMicrosecond);
// {sessions, publish_batch}: batch 1 = every output sent at once (before output bursts).
BENCHMARK(BM_OnlineStageCpuPerFrame)
    ->Args({1, 32})
    ->Args({100, 32})
    ->Args({2000, 1})
    ->Args({2000, 32})
    ->Iterations(60)
    ->Unit(benchmark::kMillisecond);
// 30 Hz: 600 ticks = 20 s each; relay first so the pipeline can report its ratio.
BENCHMARK(BM_Relay30Hz)->Iterations(600)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_Pipeline30Hz)->Iterations(600)->Unit(benchmark::kMicrosecond)->UseRealTime();
// {sessions, publish_batch, pinned, coalesce_us, hold_us, realtime}: 150 ticks = 5 s each. Pinned:
// the stage process on one CPU; realtime: the stage under SCHED_FIFO 10 (needs root or CAP_SYS_NICE;
// the stage process exits with the error otherwise and the run reports ok = 0).
BENCHMARK(BM_Capacity)
    ->ArgsProduct({{500, 1000, 1500, 2000, 2500, 3000}, {64}, {1}, {0}, {1000}, {0}})  // the defaults
    ->ArgsProduct({{2000, 2500, 3000, 3500}, {64}, {1}, {0}, {1000}, {10}})  // the defaults, real-time priority
    ->ArgsProduct({{1000, 2000}, {32}, {1}, {0}, {0}, {0}})  // no hold: the defaults before §4c
    ->Args({1000, 1, 1, 0, 0, 0})    // outputs sent one by one, as before output bursts
    ->Args({1000, 32, 1, 500, 0, 0})  // coalescing input: less CPU, more latency
    ->Args({2000, 64, 0, 0, 1000, 0})  // not pinned: the I/O thread may run on the other core
    ->Iterations(150)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
// {sessions per stage, stages}: 1 stage of N, then 2 stages of ~N each, same proxy, same run
// (bench/tools/sharded_capacity.sh runs them interleaved and prints the ratios).
BENCHMARK(BM_ShardedCapacity)
    ->ArgsProduct({{250, 500, 1000}, {1, 2}})
    ->Iterations(150)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_MAIN();

// `aspace demo [--seconds N]`: the whole live pipeline on bundled real data in one command. Loads
// the demo model from the cache (or trains it from CMU subjects 07 and 35 and caches it), then
// starts `aspace capture` (replaying CMU subject 02, a walker not in the model) and `aspace online`
// as child processes of this binary on loopback TCP, serves the live monitor page (aspace monitor,
// in this process) and prints its URL, listens to their phase states and events here, prints them
// live and ends with a per-session summary. The children die with it, whatever kills it
// (PR_SET_PDEATHSIG).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <numbers>
#include <thread>

#include "Command.h"
#include "ComparisonJob.h"
#include "DataDirectory.h"
#include "WalkerTraining.h"
#include "aspace/analysis/AngleUnits.h"
#include "aspace/model/ModelFile.h"
#include "aspace/monitor/MonitorServer.h"
#include "aspace/stream/MonotonicClock.h"
#include "aspace/stream/ShutdownSignal.h"
#include "aspace/stream/Subscriber.h"

extern char** environ;

namespace aspace::cli {
namespace {

using namespace aspace::stream;
namespace fs = std::filesystem;

struct DemoOptions {
  double seconds = 20;
  std::string data = dataDirectory();
  std::string model;
  bool retrain = false;
  bool no_report = false;
  bool no_monitor = false;
  std::string http = "127.0.0.1:8090";
};

fs::path cacheDir() {
  if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x) return fs::path(x) / "aspace";
  if (const char* h = std::getenv("HOME"); h && *h) return fs::path(h) / ".cache" / "aspace";
  return fs::temp_directory_path() / "aspace-cache";
}

/// A loopback port p with p and p + 1 free just now (publish + state).
int freePortPair() {
  for (int attempt = 0; attempt < 50; ++attempt) {
    int a = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    socklen_t len = sizeof addr;
    const bool bound = ::bind(a, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0 &&
                       ::getsockname(a, reinterpret_cast<sockaddr*>(&addr), &len) == 0;
    const int port = ntohs(addr.sin_port);
    int b = ::socket(AF_INET, SOCK_STREAM, 0);
    addr.sin_port = htons(static_cast<uint16_t>(port + 1));
    const bool ok = bound && port < 65534 && ::bind(b, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    ::close(a);
    ::close(b);
    if (ok) return port;
  }
  throw std::runtime_error("demo: no free pair of loopback ports");
}

/// Starts `aspace ARGS` as a child that dies with the demo: PR_SET_PDEATHSIG sends it SIGTERM
/// (a clean stop) when this process ends, however it ends, SIGKILL included.
pid_t spawnSelf(std::vector<std::string> args) {
  std::vector<char*> argv;
  static std::string self = fs::read_symlink("/proc/self/exe").string();
  argv.push_back(self.data());
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("demo: cannot start " + self + " " + args[0] + ": " + std::strerror(errno));
  if (pid == 0) {  // the child: async-signal-safe calls only until exec
    if (::prctl(PR_SET_PDEATHSIG, SIGTERM) != 0 || ::getppid() != parent) ::_exit(127);  // the parent already gone
    ::execve(self.c_str(), argv.data(), environ);
    ::_exit(127);
  }
  return pid;
}

int stopChild(pid_t pid) {
  ::kill(pid, SIGTERM);
  int status = 0;
  for (int i = 0; i < 300; ++i) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

std::vector<std::string> cmuWalks(const DemoOptions& o, const std::string& subject) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(fs::path(o.data) / "amc" / "cmu")) {
    const std::string name = e.path().filename().string();
    if (e.path().extension() == ".amc" && name.starts_with(subject + "_")) files.push_back(e.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string modelPath(const DemoOptions& o) {
  if (!o.model.empty()) return o.model;
  const fs::path path = cacheDir() / "demo-cmu-07-35.aspace";
  if (!o.retrain && fs::exists(path)) {
    // A cache written before model file 1.2 has no heel peaks: train again rather than track
    // without them. An unreadable cache is retrained too.
    bool current = false;
    try {
      current = model::ModelFile::load(path.string()).rightHeelPeak.known();
    } catch (const std::exception&) {
    }
    if (current) {
      std::cout << "demo: model " << path.string() << " (cached)\n";
      return path.string();
    }
    std::cout << "demo: cached model " << path.string() << " predates heel peaks; retraining\n";
  }
  std::vector<std::string> files = cmuWalks(o, "07");
  for (const auto& f : cmuWalks(o, "35")) files.push_back(f);
  std::cout << "demo: training on " << files.size() << " CMU walks of subjects 07 and 35 ...\n";
  const analysis::ActionModel model = trainOnRecordings(files);
  fs::create_directories(path.parent_path());
  model::ModelFile::save(model, path.string());
  std::cout << "demo: model (m = " << model.m << ", " << model.keyFrameCount() << " key-frames, " << model.stridesUsed
            << " strides) cached at " << path.string() << "\n";
  return path.string();
}

struct SessionSummary {
  std::uint64_t phases = 0, keyframes = 0, acquired = 0, lost = 0;
  std::int64_t strides = 0;
  double duration_sum = 0;
  int durations = 0;
  double last_phase = 0, last_confidence = 0;
  std::string status;
  std::vector<double> latency_us;
  std::map<std::string, double> limb_sum;
  int summaries = 0;
};

constexpr double kDemoStepsPerStride = 2.0;                           // cadence: two steps a stride
constexpr std::int64_t kDemoPrintEveryNs = 500'000'000;               // the live phase lines, twice a second

// The offline comparison first (docs/method.md §7-8): CMU subject 07 against 35 in the model's aSpace.
void demoOfflineReport(const DemoOptions& o, const std::string& model) {
  const fs::path out = cacheDir() / "demo-report-07-vs-35";
  ComparisonOptions co;
  co.modelPath = model;
  compareWalkers(model::ModelFile::load(model), cmuWalks(o, "07"), cmuWalks(o, "35"), ComparisonLabels{"07", "35"},
                 out.string(), co);
  std::cout << "demo: comparison report of CMU subjects 07 vs 35: " << (out / "report.html").string() << "\n";
}

// The live monitor on both publishers: phase and events from the stage, frames from the capture.
std::unique_ptr<monitor::MonitorServer> demoStartMonitor(const DemoOptions& o, const std::string& model,
                                                         const std::string& cap_ep, const std::string& onl_ep) {
  monitor::MonitorOptions mo;
  mo.bus.endpoints = {onl_ep, cap_ep};
  mo.model = model;
  mo.http = o.http;
  std::unique_ptr<monitor::MonitorServer> live_monitor;
  try {
    live_monitor = std::make_unique<monitor::MonitorServer>(mo);
  } catch (const std::runtime_error& e) {
    std::cout << "demo: " << e.what() << "; the monitor takes any free port instead\n";
    mo.http = "127.0.0.1:0";
    live_monitor = std::make_unique<monitor::MonitorServer>(mo);
  }
  live_monitor->start();
  std::cout << "demo: live monitor at " << live_monitor->url() << " (open it in a browser while the demo runs)\n" << std::flush;
  return live_monitor;
}

// Tallies and prints what the stage publishes, per session.
class DemoListener {
 public:
  explicit DemoListener(std::int64_t start) : next_print_(start) {}

  void phase(const proto::PhaseState& p, std::int64_t now) {
    SessionSummary& s = sessions[p.session()];
    ++s.phases;
    s.last_phase = p.phase();
    s.last_confidence = p.confidence();
    s.status = proto::TrackingStatus_Name(p.status());
    if (p.latency().capture_ns() > 0) s.latency_us.push_back((now - p.latency().capture_ns()) / 1e3);
    if (now < next_print_) return;
    next_print_ = now + kDemoPrintEveryNs;
    for (const auto& [name, x] : sessions)
      std::cout << "  phase " << std::setw(6) << name << "  " << std::setw(5) << x.last_phase << "  "
                << std::string(static_cast<int>(x.last_phase * 40), '=') << std::string(40 - static_cast<int>(x.last_phase * 40), ' ')
                << " conf " << x.last_confidence << "  " << x.status << "\n";
  }

  void event(const proto::PhaseEvent& e) {
    SessionSummary& s = sessions[e.session()];
    std::cout << "event " << e.session() << " t=" << e.time_s() << " ";
    if (e.has_keyframe()) {
      ++s.keyframes;
      std::cout << "key-frame " << e.keyframe().index() << "\n";
    } else if (e.has_stride()) {
      s.strides = e.stride().stride() + 1;
      if (e.stride().duration_s() > 0) {
        s.duration_sum += e.stride().duration_s();
        ++s.durations;
      }
      std::cout << "stride " << e.stride().stride() << " completed, " << e.stride().duration_s() << " s, "
                << e.stride().cadence_steps_per_min() << " steps/min\n";
    } else if (e.has_tracking()) {
      (e.tracking().to() == proto::TRACKING_LOCKED ? s.acquired : s.lost)++;
      std::cout << "tracking " << proto::TrackingStatus_Name(e.tracking().to()) << " (" << e.tracking().reason() << ")\n";
    } else if (e.has_summary()) {
      ++s.summaries;
      std::cout << "stride " << e.summary().stride() << " deviation from the reference (deg):";
      for (const auto& l : e.summary().limbs()) {
        s.limb_sum[l.limb()] += l.deviation() * analysis::kDegreesPerRadian;
        std::cout << " " << l.limb() << "=" << std::setprecision(1) << l.deviation() * analysis::kDegreesPerRadian << std::setprecision(3);
      }
      std::cout << "\n";
    }
  }

  std::map<std::string, SessionSummary> sessions;

 private:
  std::int64_t next_print_;
};

void demoPrintSummary(const DemoOptions& o, const std::string& model, std::map<std::string, SessionSummary>& sessions) {
  std::cout << "\ndemo summary (" << o.seconds << " s, model " << model << "):\n";
  for (auto& [name, s] : sessions) {
    std::sort(s.latency_us.begin(), s.latency_us.end());
    const auto& latency = s.latency_us;  // clang 14 cannot capture a structured binding
    auto pct = [&latency](double q) {
      return latency.empty() ? 0.0 : latency[std::min(latency.size() - 1, static_cast<std::size_t>(q * latency.size()))];
    };
    std::cout << "  " << name << ": " << s.phases << " phase states, " << s.strides << " strides";
    if (s.durations)
      std::cout << " (mean " << s.duration_sum / s.durations << " s, "
                << 60.0 * kDemoStepsPerStride * s.durations / s.duration_sum << " steps/min)";
    std::cout << ", " << s.keyframes << " key-frames, tracking acquired " << s.acquired << "x lost " << s.lost
              << "x; capture->here latency p50 " << std::setprecision(0) << pct(0.5) << " us, p99 " << pct(0.99) << " us"
              << std::setprecision(3) << "\n";
    if (s.summaries) {
      std::cout << "    mean limb deviation (deg):";
      for (const auto& [limb, sum] : s.limb_sum) std::cout << " " << limb << "=" << std::setprecision(1) << sum / s.summaries;
      std::cout << std::setprecision(3) << "\n";
    }
  }
}

int runDemo(const DemoOptions& o) {
  ShutdownSignal::install();
  const std::string model = modelPath(o);
  if (!o.no_report) demoOfflineReport(o, model);
  const std::string walk1 = (fs::path(o.data) / "amc" / "cmu" / "02_01.amc").string();
  const std::string walk2 = (fs::path(o.data) / "amc" / "cmu" / "02_02.amc").string();
  const int cap = freePortPair();
  int onl = freePortPair();
  while (onl == cap || onl == cap + 1 || onl + 1 == cap) onl = freePortPair();
  const std::string cap_ep = "tcp://127.0.0.1:" + std::to_string(cap), onl_ep = "tcp://127.0.0.1:" + std::to_string(onl);
  std::cout << "demo: capture replays CMU subject 02 (not in the model) on " << cap_ep << ", online stage on " << onl_ep
            << ", for " << o.seconds << " s\n";

  zmq::context_t context(1);
  Subscriber sub(context);
  sub.subscribe(Topic::prefix(TopicKind::Phase));
  sub.subscribe(Topic::prefix(TopicKind::Events));
  sub.connect(onl_ep);
  const pid_t online = spawnSelf({"online", "--model", model, "--frames", cap_ep, "--publish", onl_ep, "--quiet"});
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const pid_t capture = spawnSelf({"capture", walk1, walk2, "--publish", cap_ep, "--loop", "--quiet"});
  std::unique_ptr<monitor::MonitorServer> live_monitor;
  if (!o.no_monitor) live_monitor = demoStartMonitor(o, model, cap_ep, onl_ep);

  Envelope env;
  const std::int64_t start = MonotonicClock::nowNs(), end = start + static_cast<std::int64_t>(o.seconds * 1e9);
  DemoListener listener(start);
  std::cout << std::fixed << std::setprecision(3);
  while (!ShutdownSignal::requested() && MonotonicClock::nowNs() < end) {
    if (sub.receive(env, 100) != ReceiveStatus::Message) continue;
    const std::int64_t now = MonotonicClock::nowNs();
    if (auto* p = std::get_if<proto::PhaseState>(&env.message)) listener.phase(*p, now);
    else if (auto* e = std::get_if<proto::PhaseEvent>(&env.message)) listener.event(*e);
  }
  if (live_monitor) live_monitor->stop();
  const int capture_rc = stopChild(capture);
  const int online_rc = stopChild(online);
  demoPrintSummary(o, model, listener.sessions);
  if (listener.sessions.empty()) {
    std::cout << "  nothing received: is loopback TCP available?\n";
    return 1;
  }
  return capture_rc == 0 && online_rc == 0 ? 0 : 1;
}

std::function<int()> configureDemo(CLI::App& sub) {
  auto o = std::make_shared<DemoOptions>();
  sub.add_option("--seconds", o->seconds, "How long to run the live pipeline")->default_val(20.0)->check(CLI::PositiveNumber);
  sub.add_option("--data", o->data, "Bundled data directory (holds amc/cmu)")->default_val(dataDirectory());
  sub.add_option("--model", o->model, "Use this model instead of the cached demo model");
  sub.add_flag("--retrain", o->retrain, "Train the demo model again even when cached");
  sub.add_flag("--no-report", o->no_report, "Skip the 07 vs 35 comparison report");
  sub.add_flag("--no-monitor", o->no_monitor, "Do not serve the live monitor page");
  sub.add_option("--http", o->http, "Where the live monitor listens (port 0: any free port)")
      ->default_val("127.0.0.1:8090")
      ->check(httpAddressCheck());
  return [o] { return runDemo(*o); };
}

}  // namespace

ASPACE_REGISTER_COMMAND(demo, "demo", "Live pipeline on bundled data: capture, online stage, monitor page and listener on loopback",
                        configureDemo);

}  // namespace aspace::cli

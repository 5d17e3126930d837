#pragma once
// The bare two-hop baseline of the latency benchmarks: a child process that relays everything from
// a SUB (connected to in_port) to a PUB (bound on out_port) with zmq::proxy. Fork it before this
// process makes any ZeroMQ context; it dies with its parent.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <zmq.hpp>

#include "LoopbackPorts.h"

namespace aspace::bench {

inline pid_t startRelay(int in_port, int out_port) {
  const pid_t pid = ::fork();
  if (pid != 0) return pid;
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  zmq::context_t context(1);
  zmq::socket_t in(context, zmq::socket_type::sub);
  zmq::socket_t out(context, zmq::socket_type::pub);
  in.set(zmq::sockopt::subscribe, "");
  in.connect(loopbackEndpoint(in_port));
  out.bind(loopbackEndpoint(out_port));
  try {
    zmq::proxy(in, out);
  } catch (...) {
  }
  ::_exit(0);
}

inline void stopRelay(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

}  // namespace aspace::bench

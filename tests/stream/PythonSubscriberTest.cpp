// The Python example subscriber (Debian python3-zmq + python3-protobuf, generated wire_pb2) against
// a live `aspace capture` of a real recording: proof that the wire contract works outside C++.
#include <gtest/gtest.h>

#include "ChildProcess.h"

namespace ASPACE_TEST_FILE {  // this file's own names in a unity batch (tests/wrap_test_files.py)

using aspace::test::ChildProcess;
using aspace::test::freePortPair;
using aspace::test::lines;

namespace {
const std::string kBinary = ASPACE_BINARY;
const std::string kScript = std::string(ASPACE_SOURCE_DIR) + "/examples/python/subscribe.py";
const std::string kWalk1 = std::string(ASPACE_DATA_DIR) + "/trc/opensim/subject01_walk1.trc";
// Debian's interpreter: it is the one with python3-zmq and python3-protobuf.
const std::string kPython = "/usr/bin/python3";
}  // namespace

TEST(PythonSubscriber, PrintsEveryFrameOfALiveCapture) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess python("python", {kPython, kScript, ep, "--no-state", "--count", "76", "--timeout", "20", "--proto",
                                 ASPACE_PROTO_PYTHON_DIR});
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--max", "--wait-subscriber", "20"});
  ASSERT_EQ(capture.wait(30000), 0) << capture.err();
  ASSERT_EQ(python.wait(30000), 0) << python.err();
  const auto out = lines(python.out());
  ASSERT_EQ(out.size(), 77u) << python.out() << python.err();
  EXPECT_EQ(out[0], "session subject01_walk1: 41 markers at 30 Hz");
  // Frame 1 = row 3 of the file: R.ASIS 620.292240 1051.771240 165.859380 mm.
  EXPECT_EQ(out[2], "frame subject01_walk1 seq=1 frame=1 t=0.033 R.ASIS=0.6203 1.0518 0.1659");
  EXPECT_EQ(out[76].rfind("frame subject01_walk1 seq=75 frame=75 t=2.500 ", 0), 0u) << out[76];
  EXPECT_NE(python.err().find("skipped garbage=0 wrong_schema=0"), std::string::npos) << python.err();
}

TEST(PythonSubscriber, GetsSessionInfoFromTheStateEndpointAtOnce) {
  const int port = freePortPair();
  const std::string ep = "tcp://127.0.0.1:" + std::to_string(port);
  ChildProcess capture("capture", {kBinary, "capture", kWalk1, "--publish", ep, "--loop", "--info-interval", "60"});
  ASSERT_TRUE(capture.waitForErr("state on", 5000)) << capture.err();
  ChildProcess python("python", {kPython, kScript, ep, "--count", "2", "--proto", ASPACE_PROTO_PYTHON_DIR});
  ASSERT_EQ(python.wait(10000), 0) << python.err();
  const auto out = lines(python.out());
  ASSERT_EQ(out.size(), 3u) << python.out();
  EXPECT_EQ(out[0], "snapshot session subject01_walk1: 41 markers at 30 Hz from " + kWalk1);
  EXPECT_EQ(out[1].rfind("frame subject01_walk1 ", 0), 0u);
  capture.signal(SIGTERM);
  EXPECT_EQ(capture.wait(1000), 0);
}
}  // namespace ASPACE_TEST_FILE

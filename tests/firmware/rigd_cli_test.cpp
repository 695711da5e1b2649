// The rigd and rigctl binaries: refusals at start, the replay command end to end, rigctl's
// exit codes, and systemd notifications (READY, STATUS, WATCHDOG) on a fake NOTIFY_SOCKET.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "tests/firmware/rigd_fixture.h"
#include "tests/support/program_launcher.h"

namespace {

using rig::testing::TempDir;

struct CommandRun {
  int exitCode = -1;
  std::string output;
};

CommandRun run(const std::string& command) {
  CommandRun r;
  const std::string out = "/tmp/rigd-cli-" + std::to_string(::getpid()) + ".out";
  const int status = std::system((command + " >" + out + " 2>&1").c_str());
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.output = rig::testing::readText(out);
  std::filesystem::remove(out);
  return r;
}

// The programs as shell command starts (through the emulator when cross-built).
std::string rigdCommand() {
  return rig::testing::shellCommand(rig::testing::rigdBinary());
}
std::string rigctlCommand() {
  return rig::testing::shellCommand(rig::testing::rigctlBinary());
}

TEST(RigdCli, BadConfigIsRefusedWithItsLine) {
  TempDir dir("badconf");
  std::ofstream(dir / "rigd.conf") << "# test\nstorage = /tmp\nqueue.limit = many\n";
  const CommandRun r = run(rigdCommand() + " --config " + (dir / "rigd.conf"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_EQ(r.output, "rigd: " + (dir / "rigd.conf") +
                          ":3: key 'queue.limit': 'many' is not a whole number\n");
}

TEST(RigdCli, MissingCamerasAreRefused) {
  TempDir dir("nocams");
  std::ofstream(dir / "rigd.conf") << "storage = /tmp\n";
  const CommandRun r = run(rigdCommand() + " --config " + (dir / "rigd.conf"));
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.output.find("key 'camera.top' is missing"), std::string::npos) << r.output;
}

TEST(RigdCli, ReplayRunsTheDaemonAndSaysWhereTheCapturesAre) {
  TempDir dir("replaycli");
  rig::testing::RecordingSpec spec;
  spec.frames = 30;
  spec.pressesAtMs = {700};
  rig::testing::writeRecording(dir / "rec", spec);
  const CommandRun r = run(rigdCommand() + " --replay " + (dir / "rec") + " --storage " +
                           (dir / "store") + " --size 128x64 --model none --speed 2 2>/dev/null");
  EXPECT_EQ(r.exitCode, 0) << r.output;
  EXPECT_NE(r.output.find("(1 presses): 1 capture(s) stored this run; 1 in " + (dir / "store") +
                          "/captures (last: " + (dir / "store") + "/captures/"),
            std::string::npos)
      << r.output;
}

TEST(RigdCli, RigctlExitCodes) {
  EXPECT_EQ(run(rigctlCommand() + " explode").exitCode, 2);
  const CommandRun absent = run(rigctlCommand() + " --socket /nonexistent/rigd.sock status");
  EXPECT_EQ(absent.exitCode, 1);
  EXPECT_NE(absent.output.find("rigd is not answering on /nonexistent/rigd.sock"),
            std::string::npos)
      << absent.output;
}

TEST(RigdCli, NotifiesSystemdReadyStatusAndWatchdog) {
  TempDir dir("notify");
  rig::testing::RecordingSpec spec;
  spec.frames = 45;  // 3 s
  rig::testing::writeRecording(dir / "rec", spec);
  const std::string path = dir / "notify.sock";
  const int fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address), 0);
  timeval timeout{0, 200000};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);

  // The emulator, when there, runs rigd in the same process, so WATCHDOG_PID still names it.
  const rig::testing::ProgramArgv rigd(
      rig::testing::rigdBinary(),
      {"--replay", dir / "rec", "--storage", dir / "store", "--size", "128x64", "--model", "none"});
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setenv("NOTIFY_SOCKET", path.c_str(), 1);
    ::setenv("WATCHDOG_USEC", "400000", 1);  // 0.4 s: a ping at least every 0.2 s
    ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
    rig::testing::execProgram(rigd);
    ::_exit(127);
  }
  std::vector<std::string> messages;
  int status = 0;
  for (int i = 0; i < 100; ++i) {
    char buffer[512];
    const ssize_t n = ::recv(fd, buffer, sizeof buffer, 0);
    if (n > 0) messages.emplace_back(buffer, static_cast<size_t>(n));
    if (::waitpid(pid, &status, WNOHANG) == pid) break;
  }
  ::close(fd);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  int ready = 0, watchdog = 0, statusLines = 0, stopping = 0;
  for (const auto& m : messages) {
    ready += m.find("READY=1") != std::string::npos;
    watchdog += m == "WATCHDOG=1";
    statusLines += m.find("STATUS=state ") != std::string::npos;
    stopping += m == "STOPPING=1";
  }
  EXPECT_EQ(ready, 1);
  EXPECT_GE(statusLines, 1);
  EXPECT_EQ(stopping, 1);
  // About 3.5 s of running at one ping per 0.2 s.
  EXPECT_GE(watchdog, 8) << messages.size() << " messages";
}

}  // namespace

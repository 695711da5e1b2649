// kill -9 at random moments: a helper loops enqueue -> process -> commit and is killed with
// SIGKILL over and over; after every kill each visible capture verifies and each inbox entry is
// complete, the next start reports the leftovers, and at the end no acknowledged capture is lost.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <filesystem>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "firmware/storage/capture_store.h"
#include "tests/storage/temp_dir.h"
#include "tests/support/program_launcher.h"

namespace rig::storage {
namespace {

namespace stdfs = std::filesystem;

struct HelperRun {
  std::vector<std::string> lines;
  int status = 0;
};

// Runs the helper; kills it with SIGKILL after `killAfter` unless it is negative.
HelperRun runHelper(const std::string& root, uint32_t seed, std::chrono::microseconds killAfter) {
  int pipeFds[2];
  if (::pipe2(pipeFds, O_CLOEXEC) != 0) std::abort();
  bool drain = killAfter.count() < 0;
  std::vector<std::string> arguments = {root, std::to_string(seed)};
  if (drain) arguments.push_back("drain");
  // Through the emulator when cross-built; it runs the helper in the process the kill hits.
  const rig::testing::ProgramArgv helper(STORAGE_CRASH_HELPER, arguments);
  pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(pipeFds[1], STDOUT_FILENO);
    rig::testing::execProgram(helper);
    ::_exit(127);
  }
  ::close(pipeFds[1]);
  if (!drain) {
    std::this_thread::sleep_for(killAfter);
    ::kill(pid, SIGKILL);
  }
  std::string output;
  char buffer[4096];
  for (ssize_t got; (got = ::read(pipeFds[0], buffer, sizeof buffer)) != 0;) {
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) break;
    output.append(buffer, static_cast<size_t>(got));
  }
  ::close(pipeFds[0]);
  HelperRun run;
  ::waitpid(pid, &run.status, 0);
  std::istringstream stream(output);
  for (std::string line; std::getline(stream, line);) run.lines.push_back(line);
  return run;
}

std::set<std::string> entries(const std::string& dir, bool hidden) {
  std::set<std::string> names;
  if (!stdfs::exists(dir)) return names;  // killed before recover() made it
  for (const auto& entry : stdfs::directory_iterator(dir)) {
    std::string name = entry.path().filename().string();
    if ((name[0] == '.') == hidden) names.insert(hidden ? entry.path().string() : name);
  }
  return names;
}

// A kill -9 tests the process-crash protocol (renames, hidden names), which does not depend on
// fsync speed: a tmpfs (/dev/shm) gives many cycles per second. RIG_STORAGE_CRASH_DIR picks
// another medium (an ext4 or SD card folder) for a manual run.
std::string crashTestBase() {
  if (const char* chosen = std::getenv("RIG_STORAGE_CRASH_DIR")) return chosen;
  if (::access("/dev/shm", W_OK) == 0 && stdfs::is_directory("/dev/shm")) return "/dev/shm";
  return stdfs::temp_directory_path().string();
}

using Clock = std::chrono::steady_clock;
using std::chrono::microseconds;

int commitsIn(const HelperRun& run) {
  int commits = 0;
  for (const std::string& line : run.lines) commits += line.rfind("committed ", 0) == 0;
  return commits;
}

TEST(StorageCrash, KillNineAtRandomMomentsLosesNothing) {
  test::TempDir dir(crashTestBase());
  const std::string root = dir.path();
  std::mt19937 random(20261212);

  microseconds maxDelay{};
  // Kill moments span the start (recover) and a few cycles: measured here, as the medium and
  // the machine's load decide both.
  {
    test::TempDir probe(crashTestBase());
    Clock::time_point start = Clock::now();
    ASSERT_EQ(runHelper(probe.path(), 0, microseconds(-1)).status, 0);
    auto startup = std::chrono::duration_cast<microseconds>(Clock::now() - start);
    // A window of several start times (sanitizer builds start slowly) shows the cycle time.
    microseconds window = std::max(microseconds(200000), 4 * startup);
    int cycles = commitsIn(runHelper(probe.path(), 0, window));
    auto cycle = cycles > 0 ? (window - startup) / cycles : window;
    std::printf("medium %s: start %lld us, cycle %lld us\n", dir.path().c_str(),
                static_cast<long long>(startup.count()), static_cast<long long>(cycle.count()));
    maxDelay = startup + std::max(microseconds(2000), 12 * cycle);
  }
  // Under load (or under emulation beside other tests) a start can take longer than the one
  // measured above; then nearly every kill lands before the helper has done anything and the
  // loop never reaches its commits. When 19 of the last 20 kills came before the helper's first
  // line (natively about 60 % do: the start is part of the window on purpose), the window widens
  // by 10 %, up to 8 times the measured one.
  const microseconds measuredMaxDelay = maxDelay;
  std::deque<bool> recentSilent;
  std::uniform_int_distribution<long long> delayUs(0, maxDelay.count());
  StoreOptions options;
  options.root = root;
  CaptureStore inspector(options);

  std::set<std::string> acknowledged;  // enqueueRaw returned: the press was accepted
  std::set<std::string> everQueued;    // seen in the inbox at any time
  std::set<std::string> verified;
  std::set<std::string> expectedLeftovers;  // hidden folders present after the last kill
  int commits = 0, kills = 0, reprocessed = 0, leftovers = 0, alreadyStored = 0;

  auto absorb = [&](const HelperRun& run) {
    std::set<std::string> pending, reportedLeftovers;
    for (const std::string& line : run.lines) {
      std::string word = line.substr(0, line.find(' '));
      std::string rest = line.substr(line.find(' ') + 1);
      if (word == "enqueued") {
        acknowledged.insert(rest);
        everQueued.insert(rest);
      } else if (word == "pending") {
        pending.insert(rest);
        everQueued.insert(rest);
      } else if (word == "committed") {
        ++commits;
        if (pending.count(rest)) ++reprocessed;
      } else if (word == "leftover") {
        reportedLeftovers.insert(rest.substr(0, rest.rfind(' ')));
        ++leftovers;
      } else if (word == "stored") {
        ++alreadyStored;
      }
    }
    // Every leftover seen after the previous kill is reported by the next start (if it got
    // that far: a kill during recover() leaves the rest for the one after).
    bool recovered = !run.lines.empty() || WIFEXITED(run.status);
    if (recovered) {
      for (const std::string& path : expectedLeftovers) {
        EXPECT_TRUE(reportedLeftovers.count(path) || !stdfs::exists(path)) << path;
      }
    }
  };

  auto checkVisibleState = [&] {
    for (const std::string& name : entries(root + "/captures", false)) {
      if (verified.count(name)) continue;
      VerifyReport report = verifyCapture(root + "/captures/" + name);
      ASSERT_TRUE(report.ok()) << name << ": " << report.problems.front();
      verified.insert(name);
    }
    for (const std::string& name : entries(root + "/inbox", false)) {
      EXPECT_NO_THROW(inspector.loadRaw(name)) << "inbox entry " << name << " incomplete";
      everQueued.insert(name);
    }
    expectedLeftovers = entries(root + "/captures", true);
    for (const std::string& path : entries(root + "/inbox", true)) expectedLeftovers.insert(path);
  };

  Clock::time_point start = Clock::now();
  for (uint32_t run = 0; (commits < 200 || kills < 50) && run < 2000; ++run) {
    HelperRun result = runHelper(root, run * 1000, microseconds(delayUs(random)));
    ASSERT_TRUE(WIFSIGNALED(result.status) && WTERMSIG(result.status) == SIGKILL)
        << "helper ended by itself, status " << result.status;
    ++kills;
    recentSilent.push_back(result.lines.empty());
    if (recentSilent.size() > 20) recentSilent.pop_front();
    if (recentSilent.size() == 20 &&
        std::count(recentSilent.begin(), recentSilent.end(), true) >= 19 &&
        maxDelay < 8 * measuredMaxDelay) {
      maxDelay = std::min(8 * measuredMaxDelay, maxDelay * 11 / 10);
      delayUs = std::uniform_int_distribution<long long>(0, maxDelay.count());
    }
    absorb(result);
    checkVisibleState();
    if (HasFatalFailure()) return;
  }
  HelperRun drain = runHelper(root, 999999, microseconds(-1));
  ASSERT_TRUE(WIFEXITED(drain.status) && WEXITSTATUS(drain.status) == 0);
  absorb(drain);
  checkVisibleState();

  // Nothing lost: every capture ever queued (acknowledged or not) is stored, complete.
  std::set<std::string> stored = entries(root + "/captures", false);
  for (const std::string& name : everQueued) EXPECT_TRUE(stored.count(name)) << name << " lost";
  for (const std::string& name : acknowledged) EXPECT_TRUE(stored.count(name)) << name;
  EXPECT_TRUE(entries(root + "/inbox", false).empty());
  EXPECT_TRUE(entries(root + "/inbox", true).empty());
  EXPECT_TRUE(entries(root + "/captures", true).empty());
  for (const std::string& name : stored)
    EXPECT_TRUE(verifyCapture(root + "/captures/" + name).ok());
  EXPECT_EQ(stored.size(), everQueued.size());
  EXPECT_GE(commits, 200);
  // The kills must have hit the interesting windows, or the test shows nothing.
  EXPECT_GT(reprocessed, 0);
  EXPECT_GT(leftovers, 0);
  std::printf(
      "kills %d (at 0-%lld us), commits %d, captures %zu, re-processed after a kill %d, "
      "leftovers reported %d, committed-but-not-retired %d, %.1f s\n",
      kills, static_cast<long long>(maxDelay.count()), commits, stored.size(), reprocessed,
      leftovers, alreadyStored, std::chrono::duration<double>(Clock::now() - start).count());
}

}  // namespace
}  // namespace rig::storage

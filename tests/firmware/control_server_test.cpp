// The control socket's ends: a request rigd stops before answering, and a connection closed
// without a word, each seen by the client (rigctl's controlRequest) as one clear line.
#include "firmware/rigd/control_server.h"

#include <gtest/gtest.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <thread>

#include "pipeline/core/error.h"

namespace rig::daemon {
namespace {

namespace fs = std::filesystem;

std::string socketPath(const std::string& name) {
  return (fs::temp_directory_path() /
          ("rig_control_" + name + "_" + std::to_string(::getpid()) + ".sock"))
      .string();
}

// Polls the server until `done` (or 5 s), calling the handler for complete requests.
template <typename Done>
void serve(ControlServer& server, const ControlServer::Handler& handler, Done done) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    std::vector<pollfd> fds;
    server.addPollFds(fds);
    ::poll(fds.data(), fds.size(), 20);
    server.handle(fds, handler, 0);
  }
}

// A `calibrate --finish` waits for a solve; rigd stops first. The waiting rigctl gets an answer
// naming the request instead of a closed connection.
TEST(ControlServer, ARequestLeftUnansweredAtCloseIsToldRigdStopped) {
  const std::string path = socketPath("close");
  ControlServer server(path);
  server.open();
  std::optional<ControlServer::ClientId> waiting;
  std::atomic<bool> answered{false};
  nlohmann::json answer;
  std::string clientError;
  std::thread client([&] {
    try {
      answer = controlRequest(path, {{"command", "calibrate"}, {"finish", true}}, 5000);
    } catch (const std::exception& e) {
      clientError = e.what();
    }
    answered = true;
  });
  serve(
      server, [&](const nlohmann::json&, ControlServer::ClientId id) { waiting = id; },
      [&] { return waiting.has_value(); });
  ASSERT_TRUE(waiting.has_value()) << "the request never arrived";
  server.close();  // as rigd does at stop, with the solve still running
  client.join();
  EXPECT_TRUE(answered);
  EXPECT_EQ(clientError, "");
  EXPECT_FALSE(answer.value("ok", true)) << answer.dump();
  EXPECT_NE(answer.value("error", std::string()).find("rigd stopped before answering 'calibrate'"),
            std::string::npos)
      << answer.dump();
  EXPECT_FALSE(fs::exists(path)) << "the socket file is left behind";
}

// A client that connected but had not sent its request yet is closed without an answer, and a
// request already answered gets only its own answer, not a second one at close.
TEST(ControlServer, AnAnsweredRequestGetsNoSecondLineAtClose) {
  const std::string path = socketPath("answered");
  ControlServer server(path);
  server.open();
  nlohmann::json answer;
  std::atomic<bool> done{false};
  std::thread client([&] {
    answer = controlRequest(path, {{"command", "status"}}, 5000);
    done = true;
  });
  serve(
      server,
      [&](const nlohmann::json&, ControlServer::ClientId id) {
        server.reply(id, {{"ok", true}, {"state", "idle"}});
      },
      [&] { return done.load(); });
  client.join();
  server.close();
  EXPECT_TRUE(answer.value("ok", false)) << answer.dump();
  EXPECT_EQ(answer.value("state", std::string()), "idle");
}

// A daemon end that reads the request and closes without a word (a crash): rigctl says so in
// one line instead of "the answer is not JSON: ''".
TEST(ControlServer, AConnectionClosedWithoutAnAnswerIsNamed) {
  const std::string path = socketPath("silent");
  const int listener = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  ASSERT_GE(listener, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  ::unlink(path.c_str());
  ASSERT_EQ(::bind(listener, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ASSERT_EQ(::listen(listener, 1), 0);
  std::thread silent([&] {
    const int fd = ::accept(listener, nullptr, nullptr);
    char chunk[256];
    [[maybe_unused]] const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    ::close(fd);
  });
  std::string error;
  try {
    controlRequest(path, {{"command", "status"}}, 5000);
  } catch (const rig::Error& e) {
    error = e.what();
  }
  silent.join();
  ::close(listener);
  ::unlink(path.c_str());
  EXPECT_NE(error.find("rigd closed the connection without an answer"), std::string::npos) << error;
}

}  // namespace
}  // namespace rig::daemon

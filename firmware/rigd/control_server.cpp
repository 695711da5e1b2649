// The control socket: accept, read one line, reply one line; and the client call rigctl uses.
#include "firmware/rigd/control_server.h"

#include <fcntl.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>

#include "drivers/log.h"
#include "pipeline/core/error.h"

namespace rig::daemon {
namespace {

constexpr int64_t kClientTimeoutNs = 5000000000;
constexpr size_t kMaxRequest = 64 * 1024;

sockaddr_un addressOf(const std::string& path) {
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  if (path.size() >= sizeof address.sun_path) {
    throw rig::Error("socket: path '" + path + "' is longer than " +
                     std::to_string(sizeof address.sun_path - 1) + " bytes");
  }
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  return address;
}

bool writeAll(int fd, const std::string& text) {
  size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<size_t>(n);
  }
  return true;
}

}  // namespace

ControlServer::ControlServer(std::string path) : path_(std::move(path)) {}

ControlServer::~ControlServer() {
  close();
}

void ControlServer::open() {
  const sockaddr_un address = addressOf(path_);
  // Another rigd on this path answers a connect; a stale file from a crash refuses it.
  {
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (probe >= 0) {
      const bool alive =
          ::connect(probe, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
      ::close(probe);
      if (alive) throw rig::Error("socket " + path_ + ": another rigd is already running there");
    }
  }
  struct stat info {};
  if (::lstat(path_.c_str(), &info) == 0) {
    if (!S_ISSOCK(info.st_mode)) {
      throw rig::Error("socket " + path_ + ": exists and is not a socket; not replacing it");
    }
    ::unlink(path_.c_str());
  }
  listenFd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (listenFd_ < 0) throw rig::Error("socket " + path_ + ": " + std::strerror(errno));
  // Owner and group only, from the moment the file exists (umask), then made exact.
  const mode_t old = ::umask(0117);
  const int bound = ::bind(listenFd_, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  const int bindErrno = errno;
  ::umask(old);
  if (bound != 0) {
    ::close(listenFd_);
    listenFd_ = -1;
    throw rig::Error("socket " + path_ + ": cannot bind: " + std::strerror(bindErrno));
  }
  ::chmod(path_.c_str(), 0660);
  if (::listen(listenFd_, 16) != 0) {
    const int e = errno;
    close();
    throw rig::Error("socket " + path_ + ": cannot listen: " + std::strerror(e));
  }
}

void ControlServer::close() {
  // A client whose request was read is waiting for its answer (a capture, a calibration solve):
  // it is told that none will come rather than finding the connection closed. Best effort and
  // never blocking: the line fits the socket's buffer, and a client that has gone is skipped.
  for (auto& [id, client] : clients_) {
    if (!client.requested) continue;
    const std::string line =
        nlohmann::json{{"ok", false},
                       {"error", "rigd stopped before answering '" + client.command +
                                     "' (its log says how far it got)"}}
            .dump() +
        "\n";
    [[maybe_unused]] const ssize_t sent =
        ::send(client.fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  }
  for (auto& [id, client] : clients_) ::close(client.fd);
  clients_.clear();
  if (listenFd_ >= 0) {
    ::close(listenFd_);
    listenFd_ = -1;
    ::unlink(path_.c_str());
  }
}

void ControlServer::addPollFds(std::vector<pollfd>& fds) const {
  if (listenFd_ >= 0) fds.push_back({listenFd_, POLLIN, 0});
  for (const auto& [id, client] : clients_) {
    if (!client.requested) fds.push_back({client.fd, POLLIN, 0});
  }
}

void ControlServer::accept(int64_t nowNs) {
  for (;;) {
    const int fd = ::accept4(listenFd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;  // EAGAIN: no more waiting
    clients_[nextId_++] = Client{fd, "", nowNs, false, ""};
  }
}

void ControlServer::drop(ClientId id) {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return;
  ::close(it->second.fd);
  clients_.erase(it);
}

void ControlServer::handle(const std::vector<pollfd>& fds, const Handler& handler, int64_t nowNs) {
  std::vector<ClientId> ready;
  for (const pollfd& p : fds) {
    if (p.revents == 0) continue;
    if (p.fd == listenFd_) {
      accept(nowNs);
      continue;
    }
    for (auto& [id, client] : clients_) {
      if (client.fd == p.fd && !client.requested) ready.push_back(id);
    }
  }
  for (ClientId id : ready) {
    Client& client = clients_.at(id);
    char chunk[4096];
    bool closed = false;
    for (;;) {
      const ssize_t n = ::recv(client.fd, chunk, sizeof chunk, 0);
      if (n > 0) {
        client.buffer.append(chunk, static_cast<size_t>(n));
        if (client.buffer.size() > kMaxRequest) break;
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      closed = n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK);
      break;
    }
    const size_t newline = client.buffer.find('\n');
    if (newline == std::string::npos) {
      if (closed || client.buffer.size() > kMaxRequest) drop(id);
      continue;
    }
    client.requested = true;
    nlohmann::json request;
    try {
      request = nlohmann::json::parse(client.buffer.substr(0, newline));
    } catch (const nlohmann::json::exception&) {
      request = nullptr;
    }
    if (!request.is_object() || !request.contains("command") || !request["command"].is_string()) {
      reply(id, {{"ok", false}, {"error", "a request is one JSON object line with \"command\""}});
      continue;
    }
    client.command = request["command"].get<std::string>();
    handler(request, id);
  }
  // Clients that connected and said nothing are not kept forever.
  std::vector<ClientId> stale;
  for (const auto& [id, client] : clients_) {
    if (!client.requested && nowNs - client.since > kClientTimeoutNs) stale.push_back(id);
  }
  for (ClientId id : stale) drop(id);
}

bool ControlServer::reply(ClientId id, const nlohmann::json& answer) {
  const auto it = clients_.find(id);
  if (it == clients_.end()) return false;
  const int fd = it->second.fd;
  // The reply may be long (a list): block for it, but not forever on a client that stopped
  // reading.
  const int flags = ::fcntl(fd, F_GETFL);
  ::fcntl(fd, F_SETFL, flags & ~O_NONBLOCK);
  timeval timeout{1, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &timeout, sizeof timeout);
  const bool sent = writeAll(fd, answer.dump() + "\n");
  drop(id);
  return sent;
}

nlohmann::json controlRequest(const std::string& path, const nlohmann::json& request,
                              int timeoutMs) {
  const sockaddr_un address = addressOf(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw rig::Error(std::string("socket: ") + std::strerror(errno));
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    const int e = errno;
    ::close(fd);
    throw rig::Error("rigd is not answering on " + path + ": " + std::strerror(e));
  }
  if (!writeAll(fd, request.dump() + "\n")) {
    ::close(fd);
    throw rig::Error(path + ": cannot send the request: " + std::strerror(errno));
  }
  std::string answer;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::milliseconds(timeoutMs);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
                          deadline - std::chrono::steady_clock::now())
                          .count();
    if (left <= 0) {
      ::close(fd);
      throw rig::Error(path + ": no answer from rigd within " + std::to_string(timeoutMs) + " ms");
    }
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left)) < 0 && errno != EINTR) break;
    if (!(p.revents & (POLLIN | POLLHUP))) continue;
    char chunk[4096];
    const ssize_t n = ::recv(fd, chunk, sizeof chunk, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(chunk, static_cast<size_t>(n));
    if (answer.find('\n') != std::string::npos) break;
  }
  ::close(fd);
  if (answer.empty()) {
    throw rig::Error(path + ": rigd closed the connection without an answer (is it stopping?)");
  }
  const size_t newline = answer.find('\n');
  try {
    return nlohmann::json::parse(answer.substr(0, newline));
  } catch (const nlohmann::json::exception&) {
    throw rig::Error(path + ": rigd's answer is not JSON: '" + answer.substr(0, 80) + "'");
  }
}

}  // namespace rig::daemon

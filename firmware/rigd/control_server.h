// rigctl's side channel: a Unix stream socket (mode 0660, owner and group only) taking one JSON
// request line per connection and answering one JSON line, possibly later (a capture replies
// once its pair is stored). Non-blocking, driven by the daemon's poll loop.
#pragma once

#include <poll.h>

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace rig::daemon {

class ControlServer {
 public:
  using ClientId = uint64_t;
  // request: the parsed line ({"command": "status", ...}); answer with reply(id, ...) now or later.
  using Handler = std::function<void(const nlohmann::json& request, ClientId id)>;

  explicit ControlServer(std::string path);
  ~ControlServer();

  // Binds and listens; refuses (rig::Error) when another rigd answers on the path. A stale
  // socket file from a crash is replaced.
  void open();
  // Tells every client still waiting for its reply that rigd stopped before answering, then
  // closes all connections and removes the socket file.
  void close();
  const std::string& path() const { return path_; }

  // The descriptors to poll (the listener and clients still sending their request).
  void addPollFds(std::vector<pollfd>& fds) const;
  // Handles whatever poll() reported for this server's descriptors; calls the handler for each
  // complete request. nowNs drops clients that send nothing for 5 s.
  void handle(const std::vector<pollfd>& fds, const Handler& handler, int64_t nowNs);
  // Sends one JSON line and closes the connection; false if the client has gone.
  bool reply(ClientId id, const nlohmann::json& answer);
  size_t clients() const { return clients_.size(); }

 private:
  struct Client {
    int fd = -1;
    std::string buffer;
    int64_t since = 0;
    bool requested = false;  // request read, waiting for the reply
    std::string command;     // the request's command, named if rigd stops before the reply
  };
  void accept(int64_t nowNs);
  void drop(ClientId id);

  std::string path_;
  int listenFd_ = -1;
  ClientId nextId_ = 1;
  std::map<ClientId, Client> clients_;
};

// rigctl's side: sends `request` to the daemon at `path` and returns its JSON answer. Throws
// rig::Error naming the socket when rigd does not answer within timeoutMs.
nlohmann::json controlRequest(const std::string& path, const nlohmann::json& request,
                              int timeoutMs);

}  // namespace rig::daemon

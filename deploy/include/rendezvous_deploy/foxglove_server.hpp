#pragma once

#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace rendezvous::deploy {

/// A live view server speaking the Foxglove WebSocket protocol
/// (`foxglove.websocket.v1`), so Foxglove or Lichtblick shows the fleet's topics as
/// they happen (docs/deployment.md, "Live view"). It advertises a fixed set of
/// channels (ROS 2 CDR messages with their `ros2msg` schemas), takes `subscribe` and
/// `unsubscribe` from each client, and sends each subscribed message as a binary
/// Message Data frame. It serves on its own thread (Boost.Asio/Beast); publish() may
/// be called from any thread. A client that does not read fast enough loses
/// messages (its queue is bounded) rather than slowing the fleet down.
class FoxgloveServer {
 public:
  struct Channel {
    std::string topic;        ///< ROS name, e.g. "/rendezvous/status"
    std::string schema_name;  ///< e.g. "rendezvous_msgs/msg/RendezvousStatus"
    std::string schema;       ///< its ros2msg definition (ros2msg_schema)
  };

  /// Binds `address:port` (port 0: any free port; port() says which) and starts
  /// serving. Binding anything but a loopback address exposes the fleet's data to
  /// the network: the docs warn about it. Throws std::runtime_error naming the
  /// address when it cannot bind.
  FoxgloveServer(const std::string& address, int port, std::vector<Channel> channels, std::string name);
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  int port() const;
  /// Sends message `data` (CDR with its encapsulation header) of channel
  /// `channel` (an index into the constructor's list) to every client subscribed
  /// to it, stamped `timestamp_ns` (nanoseconds since the epoch).
  void publish(std::size_t channel, std::uint64_t timestamp_ns, std::span<const std::uint8_t> data);
  /// Messages dropped because a client's queue was full, over all clients.
  std::uint64_t dropped() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rendezvous::deploy

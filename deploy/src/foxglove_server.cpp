// The Foxglove WebSocket protocol, v1 (foxglove.websocket.v1): serverInfo and
// advertise (JSON text frames) on connect, subscribe/unsubscribe from the client,
// Message Data binary frames (opcode 0x01, u32 subscription id, u64 timestamp,
// payload; little-endian) to it. Boost.Beast does the WebSocket part.
#include "rendezvous_deploy/foxglove_server.hpp"

#include <atomic>
#include <chrono>
#include <optional>
#include <deque>
#include <map>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>  // before Boost 1.74: its asio/awaitable.hpp uses std::exchange without it

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

namespace rendezvous::deploy {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

namespace {

constexpr const char* kSubprotocol = "foxglove.websocket.v1";
constexpr std::size_t kMaxQueued = 4096;  // frames per client before new ones are dropped

/// Whether the comma-separated Sec-WebSocket-Protocol list offers `p`.
bool offers(beast::string_view list, const std::string& p) {
  std::string s(list);
  std::size_t start = 0;
  while (start <= s.size()) {
    std::size_t end = s.find(',', start);
    if (end == std::string::npos) end = s.size();
    std::string item = s.substr(start, end - start);
    const auto a = item.find_first_not_of(" \t"), b = item.find_last_not_of(" \t");
    if (a != std::string::npos && item.substr(a, b - a + 1) == p) return true;
    start = end + 1;
  }
  return false;
}

}  // namespace

struct FoxgloveServer::Impl {
  struct Frame {
    std::shared_ptr<const std::string> bytes;
    bool text;
  };

  /// One client. Everything runs on the server's one io thread.
  class Session : public std::enable_shared_from_this<Session> {
   public:
    Session(Impl& server, tcp::socket socket) : server_(server), ws_(std::move(socket)) {}

    void start() {
      http::async_read(ws_.next_layer(), buffer_, request_,
                       [self = shared_from_this()](beast::error_code ec, std::size_t) {
                         self->on_request(ec);
                       });
    }

    void send(Frame f) {
      if (queue_.size() >= kMaxQueued) {
        server_.dropped.fetch_add(1);
        return;
      }
      queue_.push_back(std::move(f));
      if (queue_.size() == 1 && open_) write_next();
    }

    /// The Message Data frames for a message on `channel`, one per subscription to it.
    void message(std::uint32_t channel, std::uint64_t ts,
                 const std::shared_ptr<const std::vector<std::uint8_t>>& data) {
      for (const auto& [sub, ch] : subscriptions_) {
        if (ch != channel) continue;
        auto frame = std::make_shared<std::string>();
        frame->reserve(13 + data->size());
        frame->push_back(static_cast<char>(0x01));
        for (int k = 0; k < 4; ++k) frame->push_back(static_cast<char>(sub >> (8 * k)));
        for (int k = 0; k < 8; ++k) frame->push_back(static_cast<char>(ts >> (8 * k)));
        frame->append(reinterpret_cast<const char*>(data->data()), data->size());
        send({frame, false});
      }
    }

   private:
    void on_request(beast::error_code ec) {
      if (ec) return;
      if (!websocket::is_upgrade(request_) ||
          !offers(request_[http::field::sec_websocket_protocol], kSubprotocol)) {
        // Not a foxglove.websocket.v1 client: refused with 400, as the protocol asks.
        auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request,
                                                                       request_.version());
        res->set(http::field::content_type, "text/plain");
        res->body() =
            std::string("this server speaks only the ") + kSubprotocol + " WebSocket subprotocol\n";
        res->prepare_payload();
        http::async_write(ws_.next_layer(), *res,
                          [self = shared_from_this(), res](beast::error_code, std::size_t) {
                            beast::error_code ignored;
                            self->ws_.next_layer().shutdown(tcp::socket::shutdown_both, ignored);
                          });
        return;
      }
      ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
        res.set(http::field::sec_websocket_protocol, kSubprotocol);
      }));
      ws_.async_accept(request_,
                       [self = shared_from_this()](beast::error_code e) { self->on_accept(e); });
    }

    void on_accept(beast::error_code ec) {
      if (ec) return;
      open_ = true;
      server_.sessions.insert(shared_from_this());
      // serverInfo, then advertise every channel (JSON text frames), queued first.
      nlohmann::json info = {{"op", "serverInfo"},
                             {"name", server_.name},
                             {"capabilities", nlohmann::json::array()},
                             {"supportedEncodings", nlohmann::json::array()},
                             {"metadata", nlohmann::json::object()},
                             {"sessionId", std::to_string(server_.session_id)}};
      nlohmann::json channels = nlohmann::json::array();
      for (std::size_t k = 0; k < server_.channels.size(); ++k) {
        const auto& c = server_.channels[k];
        channels.push_back({{"id", k + 1},
                            {"topic", c.topic},
                            {"encoding", "cdr"},
                            {"schemaName", c.schema_name},
                            {"schema", c.schema},
                            {"schemaEncoding", "ros2msg"}});
      }
      std::deque<Frame> pending;
      pending.swap(queue_);
      queue_.push_back({std::make_shared<std::string>(info.dump()), true});
      queue_.push_back({std::make_shared<std::string>(
                            nlohmann::json{{"op", "advertise"}, {"channels", channels}}.dump()),
                        true});
      for (auto& f : pending) queue_.push_back(std::move(f));
      write_next();
      read_next();
    }

    void read_next() {
      ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        self->on_read(ec);
      });
    }

    void on_read(beast::error_code ec) {
      if (ec) {
        close();
        return;
      }
      if (ws_.got_text()) handle(beast::buffers_to_string(in_.data()));
      in_.consume(in_.size());
      read_next();
    }

    /// subscribe / unsubscribe; anything else gets a status message (level 2: error).
    void handle(const std::string& text) {
      const auto j = nlohmann::json::parse(text, nullptr, false);
      std::string error;
      if (!j.is_object() || !j.contains("op") || !j["op"].is_string()) {
        error = "not a JSON object with an op";
      } else if (j["op"] == "subscribe" && j.contains("subscriptions") &&
                 j["subscriptions"].is_array()) {
        for (const auto& s : j["subscriptions"]) {
          if (!s.contains("id") || !s.contains("channelId") || !s["id"].is_number_unsigned() ||
              !s["channelId"].is_number_unsigned() || s["channelId"].get<std::uint64_t>() == 0 ||
              s["channelId"].get<std::uint64_t>() > server_.channels.size()) {
            error = "subscribe: unknown channel or malformed subscription";
            continue;
          }
          subscriptions_[s["id"].get<std::uint32_t>()] = s["channelId"].get<std::uint32_t>();
        }
      } else if (j["op"] == "unsubscribe" && j.contains("subscriptionIds") &&
                 j["subscriptionIds"].is_array()) {
        for (const auto& id : j["subscriptionIds"])
          if (id.is_number_unsigned()) subscriptions_.erase(id.get<std::uint32_t>());
      } else {
        error = "unsupported operation";
      }
      if (!error.empty()) {
        send({std::make_shared<std::string>(
                  nlohmann::json{{"op", "status"}, {"level", 2}, {"message", error}}.dump()),
              true});
      }
    }

    void write_next() {
      if (queue_.empty() || !open_) return;
      ws_.text(queue_.front().text);
      ws_.async_write(asio::buffer(*queue_.front().bytes),
                      [self = shared_from_this()](beast::error_code ec, std::size_t) {
                        if (ec) {
                          self->close();
                          return;
                        }
                        self->queue_.pop_front();
                        self->write_next();
                      });
    }

    void close() {
      open_ = false;
      queue_.clear();
      server_.sessions.erase(shared_from_this());
    }

    Impl& server_;
    websocket::stream<tcp::socket> ws_;
    beast::flat_buffer buffer_, in_;
    http::request<http::string_body> request_;
    std::deque<Frame> queue_;
    std::map<std::uint32_t, std::uint32_t> subscriptions_;  // subscription id -> channel id
    bool open_ = false;
  };

  Impl(const std::string& address, int port, std::vector<Channel> ch, std::string n)
      : channels(std::move(ch)), name(std::move(n)), acceptor(ioc) {
    beast::error_code ec;
    const auto addr = asio::ip::make_address(address, ec);
    if (ec) throw std::runtime_error("live view: not an IP address: '" + address + "'");
    const tcp::endpoint ep(addr, static_cast<unsigned short>(port));
    acceptor.open(ep.protocol(), ec);
    if (!ec) acceptor.set_option(asio::socket_base::reuse_address(true), ec);
    if (!ec) acceptor.bind(ep, ec);
    if (!ec) acceptor.listen(asio::socket_base::max_listen_connections, ec);
    if (ec)
      throw std::runtime_error("live view: cannot listen on " + address + ":" + std::to_string(port) +
                               ": " + ec.message());
    bound_port = acceptor.local_endpoint().port();
    session_id = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
    accept();
    thread = std::thread([this] { ioc.run(); });
  }

  ~Impl() {
    asio::post(ioc, [this] {
      beast::error_code ignored;
      acceptor.close(ignored);
      sessions.clear();
    });
    work.reset();
    ioc.stop();
    if (thread.joinable()) thread.join();
  }

  void accept() {
    acceptor.async_accept([this](beast::error_code ec, tcp::socket socket) {
      if (ec) return;  // closed
      std::make_shared<Session>(*this, std::move(socket))->start();
      accept();
    });
  }

  std::vector<Channel> channels;
  std::string name;
  asio::io_context ioc;
  std::optional<asio::executor_work_guard<asio::io_context::executor_type>> work{
      asio::make_work_guard(ioc)};
  tcp::acceptor acceptor;
  std::set<std::shared_ptr<Session>> sessions;  // io thread only
  std::atomic<std::uint64_t> dropped{0};
  std::uint64_t session_id = 0;
  int bound_port = 0;
  std::thread thread;
};

FoxgloveServer::FoxgloveServer(const std::string& address, int port, std::vector<Channel> channels,
                               std::string name)
    : impl_(std::make_unique<Impl>(address, port, std::move(channels), std::move(name))) {}

FoxgloveServer::~FoxgloveServer() = default;

int FoxgloveServer::port() const { return impl_->bound_port; }

std::uint64_t FoxgloveServer::dropped() const { return impl_->dropped.load(); }

void FoxgloveServer::publish(std::size_t channel, std::uint64_t timestamp_ns,
                             std::span<const std::uint8_t> data) {
  if (channel >= impl_->channels.size()) return;
  auto bytes = std::make_shared<const std::vector<std::uint8_t>>(data.begin(), data.end());
  Impl* impl = impl_.get();
  asio::post(impl->ioc, [impl, channel, timestamp_ns, bytes] {
    for (const auto& s : impl->sessions)
      s->message(static_cast<std::uint32_t>(channel + 1), timestamp_ns, bytes);
  });
}

}  // namespace rendezvous::deploy

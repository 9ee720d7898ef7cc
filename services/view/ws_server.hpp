#pragma once
// One port, two protocols (Boost.Beast): HTTP GET serves the browser page's files from
// a directory; a WebSocket upgrade that offers the subprotocol foxglove.websocket.v1
// becomes a Foxglove session (libs/viewing/foxglove_ws.hpp): serverInfo and advertise
// on connection, subscribe / unsubscribe, binary Message Data through a per-client
// Outbox (newest message per channel while the link is busy, at most max_rate_hz).
// With `client_topics`, clients may publish (capability clientPublish): they advertise
// a JSON channel on one of those topics and send on it; `on_publish` gets each message
// (on the io thread) and returns an error for the client, or nothing. publish_time()
// sends Time messages (capability time).
// The newest message of every channel is kept: a client that subscribes gets it at
// once, also after the mission has ended. publish() may be called from any thread; all
// socket work runs on the io_context's thread.
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include <spdlog/spdlog.h>

#include <chrono>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <map>
#include <memory>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "uavrelay/viewing/foxglove_ws.hpp"

namespace uavrelay::services {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
namespace fws = viewing::ws;

class WsServer {
 public:
  struct Settings {
    std::string name = "uavrelay-view";
    std::string session_id;
    std::map<std::string, std::string> metadata;
    std::filesystem::path www;  ///< the page's files
    double max_rate_hz = 30.0;  ///< per channel and client
    std::vector<std::string> capabilities;  ///< serverInfo's ("clientPublish", "time")
    std::set<std::string> client_topics;    ///< topics clients may publish on (JSON)
    /// A client's message on one of them: an error text for the client, or empty.
    std::function<std::string(const std::string& topic, const std::string& payload)> on_publish;
  };

  WsServer(asio::io_context& io, const tcp::endpoint& at, Settings settings, std::vector<fws::Channel> channels)
      : io_(io), acceptor_(io, at), settings_(std::move(settings)), channels_(std::move(channels)) {
    accept();
  }
  [[nodiscard]] std::uint16_t port() const { return acceptor_.local_endpoint().port(); }

  /// A new message on a channel (any thread).
  void publish(std::uint32_t channel, std::uint64_t t_ns, std::string payload) {
    asio::post(io_, [this, channel, t_ns, p = std::move(payload)]() mutable {
      latest_[channel] = {t_ns, p};
      for (auto it = sessions_.begin(); it != sessions_.end();) {
        if (auto s = it->lock()) {
          s->offer(channel, t_ns, p);
          ++it;
        } else {
          it = sessions_.erase(it);
        }
      }
    });
  }
  /// A Time message (the replay's current time) to every client (any thread).
  void publish_time(std::uint64_t t_ns) {
    asio::post(io_, [this, t_ns] {
      latest_time_ = t_ns;
      for (const auto& w : sessions_) {
        if (auto s = w.lock()) s->time(t_ns);
      }
    });
  }
  [[nodiscard]] long clients_served() const { return clients_.load(); }

 private:
  class WsSession : public std::enable_shared_from_this<WsSession> {
   public:
    WsSession(WsServer& server, tcp::socket socket) : server_(server), ws_(std::move(socket)), timer_(server.io_),
          outbox_(server.settings_.max_rate_hz) {}

    void start(http::request<http::string_body> req) {
      ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
      ws_.set_option(websocket::stream_base::decorator([](websocket::response_type& res) {
        res.set(http::field::sec_websocket_protocol, fws::kSubprotocol);
        res.set(http::field::server, "uavrelay-view");
      }));
      ws_.async_accept(req, [self = shared_from_this()](beast::error_code ec) {
        if (ec) return spdlog::warn("websocket handshake failed: {}", ec.message());
        self->on_open();
      });
    }
    void offer(std::uint32_t channel, std::uint64_t t_ns, const std::string& payload) {
      outbox_.offer(channel, t_ns, payload);
      pump();
    }
    void time(std::uint64_t t_ns) {
      time_ = t_ns;
      pump();
    }

   private:
    void on_open() {
      ++server_.clients_;
      server_.sessions_.push_back(weak_from_this());
      text_.push_back(fws::server_info_json(server_.settings_.name, server_.settings_.session_id, server_.settings_.metadata,
                                            server_.settings_.capabilities));
      text_.push_back(fws::advertise_json(server_.channels_));
      time_ = server_.latest_time_;
      read();
      pump();
    }
    void read() {
      ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (ec) return;  // closed; the session ends with its last handler
        if (self->ws_.got_text()) {
          self->on_text(beast::buffers_to_string(self->in_.data()));
        } else {
          self->on_binary(beast::buffers_to_string(self->in_.data()));
        }
        self->in_.consume(self->in_.size());
        self->read();
      });
    }
    void on_text(const std::string& text) {
      const auto op = fws::parse_client_message(text);
      if (const auto* s = std::get_if<fws::Subscribe>(&op)) {
        for (const auto& [sub, channel] : s->subscriptions) {
          if (!server_.known(channel)) {
            text_.push_back(fws::status_json(2, "no channel " + std::to_string(channel)));
            continue;
          }
          if (auto err = outbox_.subscribe(sub, channel); !err.empty()) {
            text_.push_back(fws::status_json(2, err));
            continue;
          }
          if (const auto it = server_.latest_.find(channel); it != server_.latest_.end()) {
            outbox_.offer(channel, it->second.first, it->second.second);
          }
        }
      } else if (const auto* u = std::get_if<fws::Unsubscribe>(&op)) {
        for (auto id : u->subscription_ids) outbox_.unsubscribe(id);
      } else if (const auto* a = std::get_if<fws::ClientAdvertise>(&op)) {
        for (const auto& c : a->channels) {
          if (server_.settings_.client_topics.count(c.topic) == 0 || c.encoding != "json") {
            text_.push_back(fws::status_json(2, "clients may publish only JSON on " + topics_text()));
            continue;
          }
          client_channels_[c.id] = c.topic;
        }
      } else if (const auto* ua = std::get_if<fws::ClientUnadvertise>(&op)) {
        for (auto id : ua->channel_ids) client_channels_.erase(id);
      } else if (const auto* x = std::get_if<fws::Unsupported>(&op)) {
        text_.push_back(fws::status_json(1, "not supported here: " + x->op));
      } else {
        text_.push_back(fws::status_json(2, "malformed message: " + std::get<fws::Malformed>(op).why));
      }
      pump();
    }
    void on_binary(const std::string& frame) {
      std::string why;
      const auto m = fws::parse_client_binary(frame, why);
      if (!m) {
        text_.push_back(fws::status_json(2, why));
      } else if (const auto it = client_channels_.find(m->channel_id); it == client_channels_.end()) {
        text_.push_back(fws::status_json(2, "no client channel " + std::to_string(m->channel_id) + " advertised"));
      } else if (server_.settings_.on_publish) {
        if (auto err = server_.settings_.on_publish(it->second, m->payload); !err.empty()) text_.push_back(fws::status_json(2, err));
      }
      pump();
    }
    [[nodiscard]] std::string topics_text() const {
      std::string t;
      for (const auto& x : server_.settings_.client_topics) {
        if (!t.empty()) t += ", ";
        t += x;
      }
      return t.empty() ? "no topic (this server takes no client messages)" : t;
    }
    // One write at a time: text first (protocol messages), the time, then the outbox's frames.
    void pump() {
      if (writing_ || !open()) return;
      if (!text_.empty()) {
        out_ = std::move(text_.front());
        text_.pop_front();
        write(true);
        return;
      }
      if (time_) {
        out_ = fws::time_message(*time_);
        time_.reset();
        write(false);
        return;
      }
      const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
      if (auto frame = outbox_.next(now)) {
        out_ = std::move(*frame);
        write(false);
        return;
      }
      if (const auto due = outbox_.next_due_s(); due && !timer_armed_) {  // rate-limited: come back when due
        timer_armed_ = true;
        timer_.expires_after(std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(*due - now)));
        timer_.async_wait([self = shared_from_this()](beast::error_code) {
          self->timer_armed_ = false;
          self->pump();
        });
      }
    }
    void write(bool text) {
      writing_ = true;
      ws_.text(text);
      ws_.async_write(asio::buffer(out_), [self = shared_from_this()](beast::error_code ec, std::size_t) {
        self->writing_ = false;
        if (ec) return;
        self->pump();
      });
    }
    [[nodiscard]] bool open() const { return ws_.is_open(); }

    WsServer& server_;
    websocket::stream<beast::tcp_stream> ws_;
    asio::steady_timer timer_;
    fws::Outbox outbox_;
    beast::flat_buffer in_;
    std::deque<std::string> text_;
    std::optional<std::uint64_t> time_;                    ///< a Time message to send
    std::map<std::uint32_t, std::string> client_channels_;  ///< the client's channels: id -> topic
    std::string out_;
    bool writing_ = false, timer_armed_ = false;
  };

  class HttpSession : public std::enable_shared_from_this<HttpSession> {
   public:
    HttpSession(WsServer& server, tcp::socket socket) : server_(server), stream_(std::move(socket)) {}
    void start() {
      stream_.expires_after(std::chrono::seconds(30));
      http::async_read(stream_, buffer_, req_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
        if (!ec) self->on_request();
      });
    }

   private:
    void on_request() {
      if (websocket::is_upgrade(req_)) {
        const std::string offered(req_[http::field::sec_websocket_protocol]);
        if (offered.find(fws::kSubprotocol) == std::string::npos) {
          return reply(http::status::bad_request, "text/plain", std::string("offer the subprotocol ") + fws::kSubprotocol + "\n");
        }
        stream_.expires_never();
        std::make_shared<WsSession>(server_, stream_.release_socket())->start(std::move(req_));
        return;
      }
      if (req_.method() != http::verb::get && req_.method() != http::verb::head) {
        return reply(http::status::method_not_allowed, "text/plain", "GET only\n");
      }
      std::string target(req_.target());
      if (const auto q = target.find('?'); q != std::string::npos) target.resize(q);
      if (target == "/") target = "/index.html";
      static const std::regex safe("/[A-Za-z0-9_-]+\\.(html|js|css|png|svg)");  // no directories, no ..
      std::smatch m;
      if (!std::regex_match(target, m, safe)) return reply(http::status::not_found, "text/plain", "not found\n");
      std::ifstream f(server_.settings_.www / target.substr(1), std::ios::binary);
      if (!f) return reply(http::status::not_found, "text/plain", "not found\n");
      std::stringstream body;
      body << f.rdbuf();
      static const std::map<std::string, std::string> types{{"html", "text/html; charset=utf-8"}, {"js", "text/javascript"},
                                                            {"css", "text/css"}, {"png", "image/png"}, {"svg", "image/svg+xml"}};
      reply(http::status::ok, types.at(m[1].str()), body.str());
    }
    void reply(http::status status, const std::string& type, std::string body) {
      auto res = std::make_shared<http::response<http::string_body>>(status, req_.version());
      res->set(http::field::server, "uavrelay-view");
      res->set(http::field::content_type, type);
      res->set(http::field::cache_control, "no-store");
      res->keep_alive(false);
      res->body() = std::move(body);
      res->prepare_payload();
      http::async_write(stream_, *res, [self = shared_from_this(), res](beast::error_code, std::size_t) {
        beast::error_code ignored;
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      });
    }
    WsServer& server_;
    beast::tcp_stream stream_;
    beast::flat_buffer buffer_;
    http::request<http::string_body> req_;
  };

  void accept() {
    acceptor_.async_accept([this](beast::error_code ec, tcp::socket socket) {  // one io thread: no strands needed
      if (!ec) std::make_shared<HttpSession>(*this, std::move(socket))->start();
      if (acceptor_.is_open()) accept();
    });
  }
  [[nodiscard]] bool known(std::uint32_t channel) const {
    return std::any_of(channels_.begin(), channels_.end(), [&](const auto& c) { return c.id == channel; });
  }

  asio::io_context& io_;
  tcp::acceptor acceptor_;
  Settings settings_;
  std::vector<fws::Channel> channels_;
  std::map<std::uint32_t, std::pair<std::uint64_t, std::string>> latest_;  ///< io thread only
  std::optional<std::uint64_t> latest_time_;                               ///< io thread only
  std::vector<std::weak_ptr<WsSession>> sessions_;                         ///< io thread only
  std::atomic<long> clients_{0};
};

}  // namespace uavrelay::services

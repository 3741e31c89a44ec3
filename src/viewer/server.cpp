#include "viewer/server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string_view>
#include <thread>

#include "core/error.hpp"
#include "viewer/gate.hpp"
#include "viewer/request_check.hpp"
#include "viewer/view_url.hpp"
#include "viewer/viewer.hpp"

namespace vb::viewer {
namespace {

// Replies never throw: text from the request (a path, a parser's message quoting the body) may hold bytes
// that are not UTF-8; they are replaced rather than allowed to end the process.
void json_reply(httplib::Response& res, int status, const nlohmann::json& j) {
  res.status = status;
  res.set_content(j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), "application/json");
}
void error_reply(httplib::Response& res, int status, const std::string& msg) {
  json_reply(res, status, {{"error", msg}, {"status", status}});
}

const detail::WebAsset* asset(const std::string& name) {
  for (std::size_t i = 0; i < detail::kWebAssetCount; ++i)
    if (name == detail::kWebAssets[i].name) return &detail::kWebAssets[i];
  return nullptr;
}

// A non-negative integer query parameter, or `fallback` when absent; nullopt when malformed.
std::optional<std::uint64_t> uint_param(const httplib::Request& req, const char* key,
                                        std::uint64_t fallback) {
  if (!req.has_param(key)) return fallback;
  const std::string v = req.get_param_value(key);
  if (v.empty() || v.size() > 19 ||
      !std::all_of(v.begin(), v.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  return std::stoull(v);
}

// A finite number query parameter (a frame pixel: decimals allowed), nullopt when absent or malformed.
std::optional<double> number_param(const httplib::Request& req, const char* key) {
  if (!req.has_param(key)) return std::nullopt;
  const std::string v = req.get_param_value(key);
  if (v.empty() || v.size() > 32 ||
      !std::all_of(v.begin(), v.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.' || c == '-'; }))
    return std::nullopt;
  char* end = nullptr;
  const double d = std::strtod(v.c_str(), &end);
  if (end != v.c_str() + v.size() || !std::isfinite(d)) return std::nullopt;
  return d;
}

// httplib's server with its connections handed to the Gate: listen_internal accepts and passes each socket,
// through the task queue, to process_and_close_socket, which here gives it to the gate and returns at once;
// the gate's workers then answer each request with httplib's own process_request.
class GatedHttp final : public httplib::Server {
 public:
  Gate* gate = nullptr;
  bool serve(httplib::Stream& s, bool close_connection, bool& connection_closed) {
    return process_request(s, close_connection, connection_closed, nullptr);
  }
  // httplib listens with a backlog of 5: a burst of connects past it waits for the kernel's SYN retries (a
  // second or more each), so the backlog is raised once bound (listen() again only changes it).
  void raise_backlog() {
    if (svr_sock_ != INVALID_SOCKET) ::listen(svr_sock_, SOMAXCONN);
  }

 private:
  bool process_and_close_socket(socket_t sock) override {
    gate->admit(sock);
    return true;
  }
};

// Runs the listener's hand-over on the listener itself (admit only queues the socket).
struct InlineQueue final : httplib::TaskQueue {
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// Counts a long poll that waits; at most `cap` at once.
class PollSlot {
 public:
  PollSlot(std::atomic<int>& n, int cap) : n_(n), held_(n.fetch_add(1) < cap) {
    if (!held_) n_.fetch_sub(1);
  }
  ~PollSlot() {
    if (held_) n_.fetch_sub(1);
  }
  PollSlot(const PollSlot&) = delete;
  PollSlot& operator=(const PollSlot&) = delete;
  bool held() const { return held_; }

 private:
  std::atomic<int>& n_;
  bool held_;
};

}  // namespace

Server::Server(Session& session, ServerOptions opt) : session_(session), opt_(std::move(opt)) {
  if (!is_loopback(opt_.host) && !opt_.allow_remote)
    throw Error("--host " + opt_.host +
                " would let other machines reach the viewer (and write views and "
                "exports into the run folder): add --allow-remote if that is intended");
  if (opt_.port < 0 || opt_.port > 65535) throw Error("--port must be 0–65535 (0: any free port)");
  if (opt_.threads < 1 || opt_.threads > 1024) throw Error("the viewer needs 1–1024 request threads");
  max_waiting_polls_ = opt_.max_waiting_polls > 0 ? opt_.max_waiting_polls : std::max(1, opt_.threads / 2);
  auto gated = std::make_unique<GatedHttp>();
  GateOptions g;
  g.workers = opt_.threads;
  g.max_connections = opt_.max_connections;
  g.max_per_peer = opt_.max_connections_per_peer;
  gate_ = std::make_unique<Gate>(g, [h = gated.get()](httplib::Stream& s, bool close, bool& closed) {
    return h->serve(s, close, closed);
  });
  gated->gate = gate_.get();
  http_ = std::move(gated);
  http_->new_task_queue = [] { return new InlineQueue; };
  http_->set_payload_max_length(opt_.max_body);
  // Only what the answers' Keep-Alive header advertises: the gate enforces its own deadlines (gate.hpp).
  http_->set_keep_alive_timeout(4);
  http_->set_keep_alive_max_count(100);
  http_->set_default_headers({{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}});
  // SO_REUSEADDR only (restart while old connections linger), never SO_REUSEPORT: a second viewer on the same
  // port must fail to bind instead of silently sharing the requests.
  http_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Before any body is read: refuse chunked bodies (httplib does not apply the payload limit to them),
  // foreign Host names and foreign Origins, and a header that holds a CR, LF or NUL once httplib has
  // percent-decoded it (the raw head was checked by the gate; httplib decodes %0D in header values).
  http_->set_pre_routing_handler([allow = opt_.allow_remote](const httplib::Request& req,
                                                             httplib::Response& res) {
    for (const auto& [name, value] : req.headers)
      if (value.find_first_of(std::string_view("\r\n\0", 3)) != std::string::npos) {
        res.set_header("Connection", "close");
        error_reply(res, 400, "the header " + name + " holds a CR, LF or NUL");
        return httplib::Server::HandlerResponse::Handled;
      }
    const std::string why = request_refusal(req.get_header_value("Host"), req.get_header_value("Origin"),
                                            req.has_header("Transfer-Encoding"), allow);
    if (why.empty()) return httplib::Server::HandlerResponse::Unhandled;
    res.set_header("Connection", "close");
    error_reply(
        res, req.has_header("Transfer-Encoding") ? 411 : (req.get_header_value("Host").empty() ? 400 : 403),
        why);
    return httplib::Server::HandlerResponse::Handled;
  });
  routes();
}

Server::~Server() {
  stop();
}

namespace {
void refuse_other_methods(httplib::Server& h);
void reply_to_errors(httplib::Server& h);
}  // namespace

void Server::routes() {
  page_routes();
  frame_route();
  api_routes();
  refuse_other_methods(*http_);
  reply_to_errors(*http_);
}

// The page, its script and the state.
void Server::page_routes() {
  auto& h = *http_;
  auto page = [](const char* name, const char* type) {
    return [name, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset(name)->text, type);
    };
  };
  // The page with the newest frame inlined, after the address's view (if any) is applied: a browser that runs
  // no script, or has not yet, shows the view.
  auto first_page = [this](const httplib::Request& req, httplib::Response& res) {
    if (!req.params.empty()) {
      const QueryPairs q(req.params.begin(), req.params.end());
      try {
        session_.call([q](Viewer& v) {
          v.apply_query(q);
          return nlohmann::json{};
        });
      } catch (const Error& e) {
        res.status = 400;
        return res.set_content(std::string("vibrobed viewer: ") + e.what() + "\n",
                               "text/plain; charset=utf-8");
      }
    }
    const auto f = session_.frame_after(0, std::chrono::milliseconds(2000));
    const std::string html = asset("index.html")->text;
    res.set_content(f ? page_with_frame(html, f->png, f->width, f->height, f->seq) : html,
                    "text/html; charset=utf-8");
  };
  h.Get("/", first_page);
  h.Get("/index.html", first_page);
  h.Get("/viewer.js", page("viewer.js", "text/javascript; charset=utf-8"));
  h.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  h.Get("/api/state",
        [this](const httplib::Request&, httplib::Response& res) { json_reply(res, 200, session_.state()); });
}

// The newest frame after a sequence number: a long poll, capped in how many wait at once.
void Server::frame_route() {
  http_->Get("/api/frame", [this](const httplib::Request& req, httplib::Response& res) {
    const auto after = uint_param(req, "after", 0);
    const auto wait = uint_param(req, "wait", 2000);
    if (!after || !wait) return error_reply(res, 400, "after and wait must be non-negative integers");
    // Past the cap on waiting long polls, no wait: a newer frame if there is one, else come back later.
    const PollSlot slot(waiting_polls_, max_waiting_polls_);
    const auto until = std::chrono::steady_clock::now() +
                       std::chrono::milliseconds(slot.held() ? std::min<std::uint64_t>(*wait, 5000) : 0);
    auto f = session_.frame_after(*after, std::chrono::milliseconds(0));
    // In slices, so that a poll whose client left stops waiting (and frees its slot) within 100 ms.
    while (!f && !Gate::client_left()) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
      if (left.count() <= 0) break;
      f = session_.frame_after(*after, std::min(left, std::chrono::milliseconds(100)));
    }
    if (!f && !slot.held() && *wait > 0) {
      res.set_header("Retry-After", "1");
      return error_reply(
          res, 503, std::to_string(max_waiting_polls_) + " long polls are waiting already: retry in 1 s");
    }
    if (!f) {
      res.status = 204;
      return;
    }
    res.set_header("X-Frame-Seq", std::to_string(f->seq));
    res.set_header("X-Input-Ticket", std::to_string(f->ticket));
    res.set_header("X-View-Query", f->query);
    res.set_content(reinterpret_cast<const char*>(f->png.data()), f->png.size(), "image/png");
  });
}

// Probing a pixel, input events and the viewer's actions.
void Server::api_routes() {
  auto& h = *http_;
  h.Get("/api/probe", [this](const httplib::Request& req, httplib::Response& res) {
    const auto x = number_param(req, "x"), y = number_param(req, "y");
    if (!x || !y) return error_reply(res, 400, "probe needs x and y, frame pixels as numbers");
    if (*x < 0 || *x >= session_.width() || *y < 0 || *y >= session_.height())
      return error_reply(res, 400,
                         "x and y must lie inside the frame (0 ≤ x < " + std::to_string(session_.width()) +
                             ", 0 ≤ y < " + std::to_string(session_.height()) + ")");
    const auto p = session_.probe(*x, *y);
    if (!p) return error_reply(res, 409, "no fields to probe yet");
    json_reply(res, 200, probe_json(*p));
  });
  h.Post("/api/input", [this](const httplib::Request& req, httplib::Response& res) {
    try {
      auto events = parse_events_text(req.body, session_.width(), session_.height());
      json_reply(res, 200, {{"ticket", session_.post(std::move(events))}});
    } catch (const Error& e) {
      error_reply(res, 400, e.what());
    }
  });
  auto action = [this](std::function<nlohmann::json(Viewer&)> fn) {
    return [this, fn](const httplib::Request&, httplib::Response& res) {
      try {
        json_reply(res, 200, session_.call(fn));
      } catch (const Error& e) {
        error_reply(res, 409, e.what());  // refused in this state (no fields yet, the export cap reached)
      }
    };
  };
  h.Post("/api/save-view", action([](Viewer& v) { return nlohmann::json{{"path", v.save_view()}}; }));
  h.Post("/api/export", action([](Viewer& v) { return nlohmann::json{{"path", v.export_figure()}}; }));
  h.Post("/api/export-frames", action([](Viewer& v) {
           return nlohmann::json{{"paths", v.export_frames()}};
         }));
}

namespace {

// The other methods on known paths: 405 with what is allowed.
void refuse_other_methods(httplib::Server& h) {
  static const std::pair<const char*, const char*> kAllowed[] = {{"/", "GET"},
                                                                 {"/index.html", "GET"},
                                                                 {"/viewer.js", "GET"},
                                                                 {"/api/state", "GET"},
                                                                 {"/api/frame", "GET"},
                                                                 {"/api/probe", "GET"},
                                                                 {"/api/input", "POST"},
                                                                 {"/api/save-view", "POST"},
                                                                 {"/api/export", "POST"},
                                                                 {"/api/export-frames", "POST"}};
  for (const auto& [path, allow] : kAllowed) {
    auto refuse = [allow = std::string(allow)](const httplib::Request& req, httplib::Response& res) {
      res.set_header("Allow", allow);
      error_reply(res, 405, req.method + " is not allowed here (" + allow + ")");
    };
    if (std::strcmp(allow, "GET") == 0) h.Post(path, refuse);
    if (std::strcmp(allow, "POST") == 0) h.Get(path, refuse);
    h.Put(path, refuse);
    h.Delete(path, refuse);
    h.Patch(path, refuse);
  }
}

// Every error as one JSON reply: unknown paths, oversized requests, exceptions.
void reply_to_errors(httplib::Server& h) {
  h.set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (res.status == 404) return error_reply(res, 404, "no such path: " + req.path);
    if (res.status == 413) return error_reply(res, 413, "request too large");
    if (res.body.empty()) error_reply(res, res.status, "request failed");
  });
  h.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr ep) {
    std::string msg = "internal error";
    try {
      std::rethrow_exception(ep);
    } catch (const std::exception& e) {
      msg = e.what();
    } catch (...) {
    }
    error_reply(res, 500, msg);
  });
}

}  // namespace

int Server::bind() {
  if (opt_.port == 0) {
    port_ = http_->bind_to_any_port(opt_.host);
    if (port_ <= 0) throw Error("could not bind to any port on " + opt_.host);
  } else {
    if (!http_->bind_to_port(opt_.host, opt_.port))
      throw Error("could not listen on " + opt_.host + ":" + std::to_string(opt_.port) +
                  " (in use by another program?): choose another with --port, or --port 0 for any free one");
    port_ = opt_.port;
  }
  static_cast<GatedHttp&>(*http_).raise_backlog();
  return port_;
}

void Server::run() {
  // httplib's stop() only acts on a server that is already listening: stop() and run() meet through these
  // flags so that a stop() that comes first (even from another thread, just before listening) still ends it.
  run_called_ = true;
  gate_->start();
  if (!stop_called_) http_->listen_after_bind();
  gate_->stop();
  run_returned_ = true;
}

void Server::stop() {
  stop_called_ = true;
  if (!http_ || !run_called_) return;
  while (!http_->is_running() && !run_returned_) std::this_thread::yield();
  http_->stop();
}

std::string Server::url() const {
  const std::string host = opt_.host.find(':') != std::string::npos ? "[" + opt_.host + "]" : opt_.host;
  return "http://" + host + ":" + std::to_string(port_) + "/";
}

}  // namespace vb::viewer

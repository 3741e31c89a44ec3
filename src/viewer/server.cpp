#include "viewer/server.hpp"

#include <httplib.h>
#include <sys/socket.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <thread>

#include "core/error.hpp"
#include "viewer/request_check.hpp"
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

}  // namespace

Server::Server(Session& session, ServerOptions opt) : session_(session), opt_(std::move(opt)) {
  if (!is_loopback(opt_.host) && !opt_.allow_remote)
    throw Error("--host " + opt_.host +
                " would let other machines reach the viewer (and write views and "
                "exports into the run folder): add --allow-remote if that is intended");
  if (opt_.port < 0 || opt_.port > 65535) throw Error("--port must be 0–65535 (0: any free port)");
  http_ = std::make_unique<httplib::Server>();
  const int threads = opt_.threads;
  http_->new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<std::size_t>(threads)); };
  http_->set_payload_max_length(opt_.max_body);
  http_->set_keep_alive_timeout(3);
  http_->set_read_timeout(5);
  http_->set_write_timeout(5);
  http_->set_default_headers({{"Cache-Control", "no-store"}, {"X-Content-Type-Options", "nosniff"}});
  // SO_REUSEADDR only (restart while old connections linger), never SO_REUSEPORT: a second viewer on the same
  // port must fail to bind instead of silently sharing the requests.
  http_->set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // Before any body is read: refuse chunked bodies (httplib does not apply the payload limit to them),
  // foreign Host names and foreign Origins.
  http_->set_pre_routing_handler([allow = opt_.allow_remote](const httplib::Request& req,
                                                             httplib::Response& res) {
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

void Server::routes() {
  auto& h = *http_;
  auto page = [](const char* name, const char* type) {
    return [name, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(asset(name)->text, type);
    };
  };
  h.Get("/", page("index.html", "text/html; charset=utf-8"));
  h.Get("/index.html", page("index.html", "text/html; charset=utf-8"));
  h.Get("/viewer.js", page("viewer.js", "text/javascript; charset=utf-8"));
  h.Get("/favicon.ico", [](const httplib::Request&, httplib::Response& res) { res.status = 204; });
  h.Get("/api/state",
        [this](const httplib::Request&, httplib::Response& res) { json_reply(res, 200, session_.state()); });
  h.Get("/api/frame", [this](const httplib::Request& req, httplib::Response& res) {
    const auto after = uint_param(req, "after", 0);
    const auto wait = uint_param(req, "wait", 2000);
    if (!after || !wait) return error_reply(res, 400, "after and wait must be non-negative integers");
    const auto f =
        session_.frame_after(*after, std::chrono::milliseconds(std::min<std::uint64_t>(*wait, 5000)));
    if (!f) {
      res.status = 204;
      return;
    }
    res.set_header("X-Frame-Seq", std::to_string(f->seq));
    res.set_header("X-Input-Ticket", std::to_string(f->ticket));
    res.set_content(reinterpret_cast<const char*>(f->png.data()), f->png.size(), "image/png");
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

  // The other methods on known paths: 405 with what is allowed.
  static const std::pair<const char*, const char*> kAllowed[] = {{"/", "GET"},
                                                                 {"/index.html", "GET"},
                                                                 {"/viewer.js", "GET"},
                                                                 {"/api/state", "GET"},
                                                                 {"/api/frame", "GET"},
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
  return port_;
}

void Server::run() {
  // httplib's stop() only acts on a server that is already listening: stop() and run() meet through these
  // flags so that a stop() that comes first (even from another thread, just before listening) still ends it.
  run_called_ = true;
  if (!stop_called_) http_->listen_after_bind();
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

#pragma once
// The viewer's HTTP backend (cpp-httplib): one page, its script, and a small JSON/PNG API over a Session.
//   GET  /[?QUERY], /viewer.js       the page (the newest frame inlined, after the address's view QUERY is
//                                    applied: view_url.hpp; 400 naming a bad key) and its script
//   GET  /api/state                  the view, the controls' rectangles, the live run's status (JSON)
//   GET  /api/frame?after=N[&wait=MS] the newest frame (PNG) once its seq > N; 204 after MS (≤ 5000); its
//                                    view as an address's query in X-View-Query
//   GET  /api/probe?x=PX&y=PY        the newest frame's map at frame pixel (PX, PY): value ± error,
//                                    x and z (mm), slice (JSON: probe_json; 409 before there are fields)
//   POST /api/input                  {"events": [...]} (viewer/input.hpp) → {"ticket": T}
//   POST /api/save-view              DIR/view.toml (and DIR/views/view_NNN.toml)
//   POST /api/export                 DIR/exports/view_NNN.png
//   POST /api/export-frames          DIR/exports/frames_NNN/slice_KK.png
// Every answer is JSON or PNG with the right status: 400 bad input (with the reason), 404 unknown path, 405
// wrong method, 409 refused in this state (no fields, export cap), 411 chunked body, 413 too large, 403 a
// Host or Origin that is not the viewer's own, 400 a head whose framing is ambiguous (two Host or
// Content-Length headers, a bare CR or LF: viewer/request_check.hpp), 408 a head slower than 4 s, 431 a head
// too large, 503 (Retry-After: 1) past the connection caps or the cap on waiting long polls. No route reads
// or writes a path a request names, so nothing outside the run folder can be reached. Connections waiting for
// a request (a slow head, an idle keep-alive) hold no thread: viewer/gate.hpp.
#include <atomic>
#include <cstddef>
#include <memory>
#include <string>

#include "viewer/request_check.hpp"
#include "viewer/session.hpp"

namespace httplib {
class Server;
}

namespace vb::viewer {

class Gate;

namespace detail {
struct WebAsset {
  const char* name;
  const char* text;
};
extern const WebAsset kWebAssets[];
extern const std::size_t kWebAssetCount;
}  // namespace detail

struct ServerOptions {
  std::string host = "127.0.0.1";
  int port = 8080;                   // 0: any free port
  bool allow_remote = false;         // needed for any host other than loopback
  std::size_t max_body = 256 << 10;  // bytes of a request body
  int threads = 16;                  // request threads (a waiting long poll holds one)
  // Long polls that wait at once, at most (0: threads / 2, at least 1). One past the cap is answered at once:
  // the newest frame when there is a newer one, else 503 with Retry-After: 1, so long polls can never take
  // the threads that other requests need.
  int max_waiting_polls = 0;
  std::size_t max_connections = 256;  // open connections, in all and from one peer address
  std::size_t max_connections_per_peer = 64;
};

class Server {
 public:
  // Throws vb::Error when the host is not loopback and allow_remote is off.
  Server(Session& session, ServerOptions opt);
  ~Server();
  // Binds and returns the port; throws vb::Error naming the port when it is taken.
  int bind();
  // Serves until stop() (from any thread).
  void run();
  void stop();
  std::string url() const;

 private:
  void routes();
  void page_routes();
  void frame_route();
  void api_routes();
  Session& session_;
  ServerOptions opt_;
  std::unique_ptr<httplib::Server> http_;
  std::unique_ptr<Gate> gate_;  // after http_: its workers call into http_, so it stops first
  int port_ = 0;
  int max_waiting_polls_ = 1;
  std::atomic<int> waiting_polls_{0};
  std::atomic<bool> run_called_{false}, stop_called_{false}, run_returned_{false};
};

}  // namespace vb::viewer

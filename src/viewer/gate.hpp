#pragma once
// The viewer's connections between requests (issue 27, item 16). httplib gives every connection a worker
// thread from accept to close, so a client that sends its head slowly (one header line every 2 s never trips
// a per-read timeout), or a tab that merely keeps its connection open, holds a worker: 17 such clients left
// the 16 workers busy and every other request waiting. The gate instead holds connections that wait for a
// request in one poll() thread, reading their heads into a buffer with a deadline for the whole head, and
// gives a connection to a worker only once its head is complete and its framing passed check_head
// (viewer/request_check.hpp); after the answer the connection comes back to the gate. It also caps the open
// connections, in all and per peer address.
#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace httplib {
class Stream;
}

namespace vb::viewer {

struct GateOptions {
  int workers = 16;                   // threads that answer requests
  std::size_t max_connections = 256;  // open at once, in all (each is a file descriptor and ≤ 16 KB)
  std::size_t max_per_peer = 64;      // open at once from one address (a browser opens about 6)
  std::chrono::milliseconds head_timeout{4000};    // the whole head, from the connect or the previous answer
  std::chrono::milliseconds body_timeout{5000};    // the whole body, after the head
  std::chrono::milliseconds write_timeout{10000};  // the whole answer
  std::size_t max_requests = 100;                  // per connection, then it is closed
};

class Gate {
 public:
  // Answers one request read from the stream (httplib's Server::process_request): false when the connection
  // failed; connection_closed is set when the request asked to close it.
  using Serve = std::function<bool(httplib::Stream&, bool close_connection, bool& connection_closed)>;
  Gate(GateOptions opt, Serve serve);
  ~Gate();
  Gate(const Gate&) = delete;
  Gate& operator=(const Gate&) = delete;

  void start();
  // Takes an accepted socket (refused with 503 past the connection caps). Any thread.
  void admit(int fd);
  // Closes every connection once the requests being answered are done, and joins the threads.
  void stop();
  // On a worker, while it answers a request: whether that request's client has closed its connection (a
  // long poll whose tab was closed stops waiting and frees its slot). False on other threads.
  static bool client_left();

  struct Conn;

 private:
  void poll_loop();
  void work_loop();
  void close_conn(std::unique_ptr<Conn> c);
  void wake();

  GateOptions opt_;
  Serve serve_;
  std::mutex m_;
  std::condition_variable ready_cv_;
  std::vector<std::unique_ptr<Conn>> incoming_;  // to the poll thread: new, or back after an answer
  std::deque<std::unique_ptr<Conn>> ready_;      // heads complete, for the workers
  std::map<std::string, std::size_t> per_peer_;
  std::size_t open_ = 0;
  bool started_ = false, stopping_ = false;
  int wake_[2] = {-1, -1};
  std::thread poller_;
  std::vector<std::thread> workers_;
};

}  // namespace vb::viewer

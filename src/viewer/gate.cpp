#include "viewer/gate.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <httplib.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <nlohmann/json.hpp>

#include "core/error.hpp"
#include "viewer/request_check.hpp"

namespace vb::viewer {

using Clock = std::chrono::steady_clock;

struct Gate::Conn {
  int fd = -1;
  std::string peer;
  std::string buf;  // bytes read and not yet consumed: the next head (and whatever followed it)
  Clock::time_point deadline;
  std::size_t served = 0;
  bool fresh = true;  // buf changed or the connection just arrived: look for a complete head
};

namespace {

thread_local int tl_serving_fd = -1;  // the socket of the request this worker answers

void address_of(int fd, bool remote, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  ip.clear();
  port = 0;
  if ((remote ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len)
              : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len)) != 0)
    return;
  char text[INET6_ADDRSTRLEN] = {0};
  if (a.ss_family == AF_INET) {
    const auto* v4 = reinterpret_cast<const sockaddr_in*>(&a);
    ::inet_ntop(AF_INET, &v4->sin_addr, text, sizeof text);
    port = ntohs(v4->sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto* v6 = reinterpret_cast<const sockaddr_in6*>(&a);
    ::inet_ntop(AF_INET6, &v6->sin6_addr, text, sizeof text);
    port = ntohs(v6->sin6_port);
  }
  ip = text;
}

// Waits until fd is ready for `events` or the deadline passes (false).
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now()).count();
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::clamp<long long>(left, 0, 60000)));
    if (r > 0) return true;
    if (r == 0 && left <= 60000) return false;
    if (r < 0 && errno != EINTR) return false;
  }
}

const char* reason(int status) {
  switch (status) {
    case 400:
      return "Bad Request";
    case 408:
      return "Request Timeout";
    case 431:
      return "Request Header Fields Too Large";
    default:
      return "Service Unavailable";
  }
}

// A short answer sent by the gate itself (the head was refused, or a cap reached), best effort: it fits in
// the socket's send buffer, and a client that does not read it loses it.
void send_refusal(int fd, int status, const std::string& why) {
  const std::string body = nlohmann::json{{"error", why}, {"status", status}}.dump();
  std::string msg = "HTTP/1.1 " + std::to_string(status) + " " + reason(status) +
                    "\r\nContent-Type: application/json\r\nContent-Length: " + std::to_string(body.size()) +
                    "\r\nCache-Control: no-store\r\nX-Content-Type-Options: nosniff\r\nConnection: close\r\n";
  if (status == 503) msg += "Retry-After: 1\r\n";
  msg += "\r\n" + body;
  (void)!::send(fd, msg.data(), msg.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

// httplib reads and writes a request through this: first the bytes the gate already read, then the socket,
// with one deadline for the whole body and one for the whole answer (a client that trickles its body or
// reads the answer a byte at a time is cut off instead of holding the worker).
class GateStream final : public httplib::Stream {
 public:
  GateStream(int fd, std::string buf, Clock::time_point read_deadline,
             std::chrono::milliseconds write_timeout)
      : fd_(fd), buf_(std::move(buf)), read_deadline_(read_deadline), write_timeout_(write_timeout) {}

  bool is_readable() const override { return off_ < buf_.size() || wait_for(fd_, POLLIN, read_deadline_); }
  bool is_writable() const override { return wait_for(fd_, POLLOUT, write_deadline()); }

  ssize_t read(char* ptr, size_t size) override {
    if (off_ >= buf_.size()) {
      buf_.resize(4096);
      off_ = 0;
      for (;;) {
        if (!wait_for(fd_, POLLIN, read_deadline_)) {
          buf_.clear();
          return -1;
        }
        const ssize_t n = ::recv(fd_, buf_.data(), buf_.size(), MSG_DONTWAIT);
        if (n > 0) {
          buf_.resize(static_cast<std::size_t>(n));
          break;
        }
        if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
        buf_.clear();
        return n;
      }
    }
    const std::size_t k = std::min(size, buf_.size() - off_);
    std::copy_n(buf_.data() + off_, k, ptr);
    off_ += k;
    return static_cast<ssize_t>(k);
  }

  ssize_t write(const char* ptr, size_t size) override {
    for (;;) {
      if (!wait_for(fd_, POLLOUT, write_deadline())) return -1;
      const ssize_t n = ::send(fd_, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
      return n;
    }
  }

  void get_remote_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, true, ip, port); }
  void get_local_ip_and_port(std::string& ip, int& port) const override { address_of(fd_, false, ip, port); }
  socket_t socket() const override { return fd_; }

  // What was read past the request (a pipelined next request), for the gate.
  std::string leftover() && { return off_ < buf_.size() ? buf_.substr(off_) : std::string(); }

 private:
  Clock::time_point write_deadline() const {
    if (!write_started_) {
      write_started_ = true;
      write_deadline_ = Clock::now() + write_timeout_;
    }
    return write_deadline_;
  }
  int fd_;
  std::string buf_;
  std::size_t off_ = 0;
  Clock::time_point read_deadline_;
  std::chrono::milliseconds write_timeout_;
  mutable bool write_started_ = false;
  mutable Clock::time_point write_deadline_;
};

}  // namespace

Gate::Gate(GateOptions opt, Serve serve) : opt_(opt), serve_(std::move(serve)) {
  if (::pipe2(wake_, O_CLOEXEC | O_NONBLOCK) != 0)
    throw Error("the viewer could not create its wake-up pipe");
}

Gate::~Gate() {
  stop();
  for (int& fd : wake_) ::close(fd);
}

void Gate::start() {
  std::lock_guard lk(m_);
  if (started_ || stopping_) return;
  started_ = true;
  poller_ = std::thread([this] { poll_loop(); });
  for (int i = 0; i < std::max(1, opt_.workers); ++i) workers_.emplace_back([this] { work_loop(); });
}

void Gate::wake() {
  const char c = 1;
  (void)!::write(wake_[1], &c, 1);
}

void Gate::admit(int fd) {
  // An answer goes out in two sends (head, body): without TCP_NODELAY the body waits for the client's delayed
  // ACK of the head, about 40 ms per request on a keep-alive connection.
  int yes = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  auto c = std::make_unique<Conn>();
  c->fd = fd;
  int port = 0;
  address_of(fd, true, c->peer, port);
  c->deadline = Clock::now() + opt_.head_timeout;
  std::string refusal;
  {
    std::lock_guard lk(m_);
    std::size_t& mine = per_peer_[c->peer];
    if (stopping_ || !started_)
      refusal = "the viewer is stopping";
    else if (open_ >= opt_.max_connections)
      refusal = "the viewer has " + std::to_string(opt_.max_connections) + " connections open: retry later";
    else if (mine >= opt_.max_per_peer)
      refusal = "this address has " + std::to_string(opt_.max_per_peer) +
                " connections open to the viewer: close some, or retry later";
    if (refusal.empty()) {
      ++mine;
      ++open_;
      incoming_.push_back(std::move(c));
    } else if (mine == 0) {
      per_peer_.erase(c->peer);
    }
  }
  if (!refusal.empty()) {
    send_refusal(fd, 503, refusal);
    ::shutdown(fd, SHUT_RDWR);
    ::close(fd);
    return;
  }
  wake();
}

void Gate::close_conn(std::unique_ptr<Conn> c) {
  ::shutdown(c->fd, SHUT_RDWR);
  ::close(c->fd);
  std::lock_guard lk(m_);
  --open_;
  if (auto it = per_peer_.find(c->peer); it != per_peer_.end() && --it->second == 0) per_peer_.erase(it);
}

void Gate::poll_loop() {
  std::vector<std::unique_ptr<Conn>> waiting;
  std::vector<pollfd> fds;
  for (;;) {
    {
      std::lock_guard lk(m_);
      if (stopping_) break;
      for (auto& c : incoming_) waiting.push_back(std::move(c));
      incoming_.clear();
    }
    // Complete heads first (a connection back from a worker may hold a pipelined request), then deadlines.
    const auto now = Clock::now();
    auto next = now + std::chrono::seconds(1);
    for (auto& c : waiting) {
      if (c->fresh) {
        c->fresh = false;
        const std::size_t end = head_end(c->buf);
        if (end != std::string::npos) {
          const HeadCheck chk = check_head(std::string_view(c->buf).substr(0, end));
          if (chk.status != 0) {
            send_refusal(c->fd, chk.status, chk.why);
            close_conn(std::move(c));
          } else {
            std::lock_guard lk(m_);
            ready_.push_back(std::move(c));
            ready_cv_.notify_one();
          }
          continue;
        }
        if (c->buf.size() >= kMaxHeadBytes) {
          send_refusal(c->fd, 431,
                       "the request's head is longer than " + std::to_string(kMaxHeadBytes) + " bytes");
          close_conn(std::move(c));
          continue;
        }
      }
      if (now >= c->deadline) {
        // A slow head is cut off whole; an idle keep-alive connection just closes.
        if (!c->buf.empty())
          send_refusal(
              c->fd, 408,
              "the request's head took longer than " + std::to_string(opt_.head_timeout.count()) + " ms");
        close_conn(std::move(c));
        continue;
      }
      next = std::min(next, c->deadline);
    }
    std::erase_if(waiting, [](const auto& c) { return !c; });

    fds.assign(1, pollfd{wake_[0], POLLIN, 0});
    for (const auto& c : waiting) fds.push_back(pollfd{c->fd, POLLIN, 0});
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(next - Clock::now()).count();
    if (::poll(fds.data(), fds.size(), static_cast<int>(std::clamp<long long>(ms, 0, 1000))) < 0 &&
        errno != EINTR)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (fds[0].revents) {
      char drain[256];
      while (::read(wake_[0], drain, sizeof drain) > 0) {
      }
    }
    for (std::size_t i = 1; i < fds.size(); ++i) {
      if (!fds[i].revents) continue;
      Conn& c = *waiting[i - 1];
      char tmp[4096];
      const std::size_t room = kMaxHeadBytes - std::min(kMaxHeadBytes, c.buf.size());
      const ssize_t n = ::recv(c.fd, tmp, std::min(sizeof tmp, std::max<std::size_t>(room, 1)), MSG_DONTWAIT);
      if (n > 0) {
        c.buf.append(tmp, static_cast<std::size_t>(n));
        c.fresh = true;
      } else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
        close_conn(std::move(waiting[i - 1]));  // the client left
      }
    }
    std::erase_if(waiting, [](const auto& c) { return !c; });
  }
  for (auto& c : waiting) close_conn(std::move(c));
}

void Gate::work_loop() {
  for (;;) {
    std::unique_ptr<Conn> c;
    {
      std::unique_lock lk(m_);
      ready_cv_.wait(lk, [&] { return stopping_ || !ready_.empty(); });
      if (stopping_) return;
      c = std::move(ready_.front());
      ready_.pop_front();
    }
    const bool last = ++c->served >= opt_.max_requests;
    GateStream s(c->fd, std::move(c->buf), Clock::now() + opt_.body_timeout, opt_.write_timeout);
    bool closed = false, ok = false;
    tl_serving_fd = c->fd;
    try {
      ok = serve_(s, last, closed);
    } catch (...) {
      ok = false;
    }
    tl_serving_fd = -1;
    c->buf = std::move(s).leftover();
    bool stopping = false;
    {
      std::lock_guard lk(m_);
      stopping = stopping_;
      if (ok && !closed && !last && !stopping) {
        c->deadline = Clock::now() + opt_.head_timeout;
        c->fresh = true;
        incoming_.push_back(std::move(c));
      }
    }
    if (c)
      close_conn(std::move(c));
    else
      wake();
  }
}

bool Gate::client_left() {
  if (tl_serving_fd < 0) return false;
  pollfd p{tl_serving_fd, POLLRDHUP, 0};
  return ::poll(&p, 1, 0) > 0 && (p.revents & (POLLRDHUP | POLLHUP | POLLERR)) != 0;
}

void Gate::stop() {
  {
    std::lock_guard lk(m_);
    if (stopping_) return;
    stopping_ = true;
  }
  wake();
  ready_cv_.notify_all();
  if (poller_.joinable()) poller_.join();
  for (auto& t : workers_)
    if (t.joinable()) t.join();
  std::vector<std::unique_ptr<Conn>> left;
  {
    std::lock_guard lk(m_);
    for (auto& c : incoming_) left.push_back(std::move(c));
    for (auto& c : ready_) left.push_back(std::move(c));
    incoming_.clear();
    ready_.clear();
  }
  for (auto& c : left) close_conn(std::move(c));
}

}  // namespace vb::viewer

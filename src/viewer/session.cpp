#include "viewer/session.hpp"

#include <cstdio>

#include "core/error.hpp"
#include "io/png.hpp"
#include "render/canvas.hpp"
#include "viewer/viewer.hpp"

namespace vb::viewer {
namespace {

using Clock = std::chrono::steady_clock;

// Redraws for a live run's new particles at most this often; input and playback redraw at once.
constexpr auto kLiveFrameInterval = std::chrono::milliseconds(66);
constexpr auto kIdlePoll = std::chrono::milliseconds(30);
// A viewer counts as watched for this long after its last frame request.
constexpr auto kWatchedFor = std::chrono::seconds(3);

}  // namespace

Session::Session(std::unique_ptr<Source> source, ViewState initial, bool panel, std::string save_to)
    : source_(std::move(source)),
      initial_(std::move(initial)),
      panel_(panel),
      save_to_(std::move(save_to)),
      width_(initial_.width),
      height_(initial_.height) {}

Session::~Session() {
  stop();
}

void Session::start() {
  thread_ = std::thread([this] { loop(); });
  std::unique_lock lk(mu_);
  frames_.wait(lk, [&] { return started_ || !start_error_.empty(); });
  if (!start_error_.empty()) {
    lk.unlock();
    thread_.join();
    throw Error(start_error_);
  }
}

void Session::stop() {
  {
    std::lock_guard lk(mu_);
    stopping_ = true;
  }
  wake_.notify_all();
  frames_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::uint64_t Session::post(std::vector<InputEvent> events) {
  std::lock_guard lk(mu_);
  // A client that floods input gets its oldest moves dropped, never its clicks: the queue stays bounded.
  if (queued_.size() + events.size() > 4 * kMaxEvents) {
    std::vector<InputEvent> kept;
    for (auto& e : queued_)
      if (e.type != EventType::move) kept.push_back(std::move(e));
    queued_ = std::move(kept);
  }
  for (auto& e : events) queued_.push_back(std::move(e));
  queued_ticket_ = ++next_ticket_;
  wake_.notify_all();
  return queued_ticket_;
}

std::shared_ptr<const Frame> Session::frame_after(std::uint64_t after, std::chrono::milliseconds timeout) {
  std::unique_lock lk(mu_);
  last_poll_ = Clock::now();
  frames_.wait_for(lk, timeout, [&] { return stopping_ || (latest_ && latest_->seq > after); });
  if (latest_ && latest_->seq > after) return latest_;
  return nullptr;
}

nlohmann::json Session::state() {
  std::lock_guard lk(mu_);
  return state_;
}

nlohmann::json Session::call(std::function<nlohmann::json(Viewer&)> fn) {
  Call c{std::move(fn), {}, {}, false};
  std::unique_lock lk(mu_);
  if (stopping_) throw Error("the viewer is shutting down");
  calls_.push_back(&c);
  wake_.notify_all();
  calls_done_.wait(lk, [&] { return c.done; });
  if (!c.error.empty()) throw Error(c.error);
  return c.result;
}

std::optional<Probe> Session::probe(double px, double py) {
  Shown s;
  {
    std::lock_guard lk(mu_);
    s = shown_;
  }
  // The fields are immutable and shared: the probe needs no lock and never waits for the render thread.
  if (!s.fields) return std::nullopt;
  return probe_frame(*s.fields, s.view, s.panel, px, py);
}

void Session::publish(std::shared_ptr<Frame> f, nlohmann::json state, Shown shown) {
  {
    std::lock_guard lk(mu_);
    latest_ = std::move(f);
    state_ = std::move(state);
    shown_ = std::move(shown);
    started_ = true;
  }
  frames_.notify_all();
}

struct Session::RenderThread {
  std::unique_ptr<render::Canvas> canvas;
  std::unique_ptr<Viewer> viewer;
  std::string renderer;
  std::uint64_t fields_version = 0, snapshot_version = 0, seq = 0, ticket = 0;
  std::shared_ptr<const Snapshot> snapshot;
  render::ParticleView particles;
  Clock::time_point last_frame{}, last_tick = Clock::now();
  bool dirty = true;
};

// The canvas and the viewer; false (with start_error_ set for start()) when there is no GL.
bool Session::start_renderer(RenderThread& rt) {
  try {
    rt.canvas = std::make_unique<render::Canvas>();
    rt.renderer = rt.canvas->gl().renderer() + ", OpenGL " + rt.canvas->gl().version();
    rt.viewer = std::make_unique<Viewer>(*rt.canvas, initial_, save_to_.empty() ? source_->dir() : save_to_,
                                         source_->label());
    rt.viewer->set_panel(panel_);
  } catch (const std::exception& e) {
    std::lock_guard lk(mu_);
    start_error_ = std::string("the viewer could not start its renderer: ") + e.what();
    frames_.notify_all();
    return false;
  }
  return true;
}

// Waits for input, calls or the next playback step and takes them; false when the session stops.
bool Session::next_work(RenderThread& rt, std::vector<InputEvent>& events, std::deque<Call*>& calls) {
  std::unique_lock lk(mu_);
  const bool playing = rt.viewer->playing();
  wake_.wait_for(lk, playing ? std::chrono::milliseconds(15) : kIdlePoll,
                 [&] { return stopping_ || !queued_.empty() || !calls_.empty(); });
  if (stopping_) return false;
  events.swap(queued_);
  calls.swap(calls_);
  if (!events.empty()) rt.ticket = queued_ticket_;
  return true;
}

// New fields, and a live run's new particles and status, into the viewer.
void Session::sync_source(RenderThread& rt) {
  std::uint64_t v = 0;
  auto fs = source_->fields(&v);
  if (v != rt.fields_version && fs) {
    rt.viewer->set_fields(fs);
    rt.fields_version = v;
    rt.dirty = true;
  }
  if (!source_->live()) return;
  std::uint64_t sv = 0;
  auto s = source_->snapshot(&sv);
  // New particles are drawn only while someone is watching: an unwatched live run costs no rendering.
  bool watched;
  {
    std::lock_guard lk(mu_);
    watched = Clock::now() - last_poll_ < kWatchedFor;
  }
  if (watched && sv != rt.snapshot_version && s && Clock::now() - rt.last_frame >= kLiveFrameInterval) {
    rt.snapshot = s;
    rt.particles = rt.snapshot->view();
    rt.viewer->set_particles(&rt.particles);
    rt.snapshot_version = sv;
    rt.dirty = true;
  }
  const LiveStatus st = source_->status();
  rt.viewer->set_live({st.running, st.lines, [this](bool r) { source_->set_running(r); }});
}

// The viewer's frame as PNG with its state, published to the waiters.
void Session::render_frame(RenderThread& rt, Clock::time_point now) {
  Viewer& viewer = *rt.viewer;
  auto f = std::make_shared<Frame>();
  const io::Image img = viewer.frame();
  f->seq = ++rt.seq;
  f->ticket = rt.ticket;
  f->width = img.width;
  f->height = img.height;
  f->png = io::encode_png(img, io::PngOptions::movie());
  nlohmann::json st = viewer.state_json();
  st["frame"] = f->seq;
  st["ticket"] = f->ticket;
  st["renderer"] = rt.renderer;
  st["live_source"] = source_->live();
  f->query = st.value("query", "");
  publish(std::move(f), std::move(st),
          {viewer.fields(), viewer.state(), viewer.panel_on() ? viewer.panel_rect() : render::Rect{}});
  rt.last_frame = now;
  rt.dirty = false;
}

void Session::finish_calls(const std::deque<Call*>& calls) {
  if (calls.empty()) return;
  {
    std::lock_guard lk(mu_);
    for (Call* c : calls) c->done = true;
  }
  calls_done_.notify_all();
}

void Session::loop() {
  RenderThread rt;
  if (!start_renderer(rt)) return;
  while (true) {
    std::vector<InputEvent> events;
    std::deque<Call*> calls;
    if (!next_work(rt, events, calls)) break;
    std::string error;
    try {
      sync_source(rt);
      if (!events.empty()) {
        rt.viewer->apply(events);
        rt.dirty = true;
      }
      for (Call* c : calls) {
        try {
          c->result = c->fn(*rt.viewer);
        } catch (const std::exception& e) {
          c->error = e.what();
        }
        rt.dirty = true;
      }
      const auto now = Clock::now();
      if (rt.viewer->tick(std::chrono::duration<double>(now - rt.last_tick).count())) rt.dirty = true;
      rt.last_tick = now;
      if (rt.dirty) render_frame(rt, now);
    } catch (const std::exception& e) {
      error = e.what();
      std::fprintf(stderr, "vibrobed serve: %s\n", e.what());
    }
    finish_calls(calls);
    if (!error.empty()) {
      std::lock_guard lk(mu_);
      if (!started_) {
        start_error_ = error;
        frames_.notify_all();
        break;
      }
    }
  }
  // Wake anyone still waiting on a call.
  std::lock_guard lk(mu_);
  for (Call* c : calls_) {
    c->error = "the viewer stopped";
    c->done = true;
  }
  calls_.clear();
  calls_done_.notify_all();
}

}  // namespace vb::viewer

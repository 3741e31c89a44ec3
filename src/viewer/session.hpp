#pragma once
// A viewer on its own render thread (which owns the off-screen GL context): requests from any thread post
// input and wait for frames; nothing they do blocks the simulation or touches the GL context. Frames are
// rendered on demand (input, new data, playback) and kept PNG-encoded, newest only, with a sequence number
// that long-polling clients wait on. Every browser tab sees the same view.
#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "viewer/input.hpp"
#include "viewer/source.hpp"
#include "viewer/view_frame.hpp"
#include "viewer/view_state.hpp"

namespace vb::viewer {

class Viewer;

struct Frame {
  std::uint64_t seq = 0;     // 1, 2, … in the order rendered
  std::uint64_t ticket = 0;  // the last input ticket whose events this frame shows
  int width = 0, height = 0;
  std::vector<unsigned char> png;
  std::string query;  // the view it shows as an address's query (view_url.hpp)
};

class Session {
  using Clock = std::chrono::steady_clock;
  struct Call;

 public:
  // `save_to`: where Save view and Export write ("": the source's folder, Source::dir).
  Session(std::unique_ptr<Source> source, ViewState initial, bool panel = true, std::string save_to = "");
  ~Session();  // stops the render thread
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  // Starts the render thread and waits for its first frame. Throws what the thread threw on start (no GL).
  void start();
  void stop();

  // Queues input for the next frame; returns its ticket (frames carry the last ticket they include).
  std::uint64_t post(std::vector<InputEvent> events);
  // The newest frame if its seq > after, else waits up to `timeout` for one; null when none came.
  std::shared_ptr<const Frame> frame_after(std::uint64_t after, std::chrono::milliseconds timeout);
  // The viewer's state after the newest frame, with the frame's seq and the GL renderer.
  nlohmann::json state();
  // What the newest frame shows under its pixel (px, py) (probe_frame: over the panel is not over the map),
  // computed on the caller's thread from that frame's fields and view; nullopt before there are fields.
  std::optional<Probe> probe(double px, double py);
  // Runs `fn` on the render thread (between frames) and returns its result; rethrows its vb::Error.
  nlohmann::json call(std::function<nlohmann::json(Viewer&)> fn);

  int width() const { return width_; }
  int height() const { return height_; }
  Source& source() { return *source_; }

 private:
  void loop();
  // The render thread's own state and its steps (session.cpp): what the source gave last, what was drawn.
  struct RenderThread;
  bool start_renderer(RenderThread& rt);
  bool next_work(RenderThread& rt, std::vector<InputEvent>& events, std::deque<Call*>& calls);
  void sync_source(RenderThread& rt);
  void render_frame(RenderThread& rt, Clock::time_point now);
  void finish_calls(const std::deque<Call*>& calls);
  // The newest frame and what it showed (for probe).
  struct Shown {
    std::shared_ptr<const render::FieldSet> fields;
    ViewState view;
    render::Rect panel;
  };
  void publish(std::shared_ptr<Frame> f, nlohmann::json state, Shown shown);

  std::unique_ptr<Source> source_;
  ViewState initial_;
  bool panel_;
  std::string save_to_;
  int width_, height_;

  std::mutex mu_;
  std::condition_variable wake_;    // the render thread: input, calls, stop
  std::condition_variable frames_;  // waiters for a new frame
  std::vector<InputEvent> queued_;
  std::uint64_t next_ticket_ = 0, queued_ticket_ = 0;
  struct Call {
    std::function<nlohmann::json(Viewer&)> fn;
    nlohmann::json result;
    std::string error;
    bool done = false;
  };
  std::deque<Call*> calls_;
  std::condition_variable calls_done_;
  std::shared_ptr<const Frame> latest_;
  nlohmann::json state_;
  Shown shown_;
  std::string start_error_;
  bool started_ = false, stopping_ = false;
  std::chrono::steady_clock::time_point last_poll_{};  // of the newest frame request
  std::thread thread_;
};

}  // namespace vb::viewer

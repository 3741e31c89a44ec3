#pragma once
// Movie frames as the Samples stream: DIR/frames/frame_%05d.png from 0, rendered on the caller's thread
// (which owns the GL context) and PNG-encoded off it, through a bounded queue, so a movie costs the
// simulation little more than the render. Every frame is written atomically (temporary file, fsync, rename);
// frames already on disk (a resumed run) are skipped without rendering. finish() makes DIR/movie.mp4 with
// ffmpeg when it is installed, and prints the exact command otherwise.
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/movie_frame.hpp"

namespace vb::render {

struct FrameSinkOptions {
  std::string dir;  // output folder; frames go to DIR/frames
  MovieStyle style;
  int queue_depth = 8;  // frames waiting for the encoders before push() blocks
  // Encoder threads. Two by default: most of a frame's write is the wait in fsync (~20 ms against ~8 ms of
  // encoding on these machines), and a second writer overlaps those waits without needing another core.
  int encoders = 2;
  double fps = 30;  // playback rate of movie.mp4
  bool make_movie = true;
  int crf = 23;             // H.264 constant rate factor (0 … 51)
  bool keep_frames = true;  // false: delete the frames once movie.mp4 is made (never before)
};

class FrameSink {
 public:
  FrameSink(Canvas& canvas, FrameSinkOptions opt);
  ~FrameSink();  // drains the queue; never runs ffmpeg
  FrameSink(const FrameSink&) = delete;
  FrameSink& operator=(const FrameSink&) = delete;

  // The next frame, or frame `index` (the numbering goes on from there: a run resumed after its first
  // frames). camera_x: the framed view's centre (render_movie_frame). Rethrows an error of the encoder thread
  // (e.g. a full disk).
  void push(const ParticleView& p, const Underlay* u = nullptr,
            double camera_x = std::numeric_limits<double>::quiet_NaN(), std::int64_t index = -1);
  // Frame i is on disk already: the caller need not build it (push skips it too), and counts it with skip().
  bool exists(std::int64_t i) const;
  void skip(std::int64_t i) {
    next_ = i + 1;
    ++skipped_;
  }
  const MovieStyle& style() const { return opt_.style; }
  // Waits until every frame pushed so far is on disk.
  void drain();
  // Waits for every frame, then makes the movie (or prints how). Returns the movie's path, or "" if none.
  // Without keep_frames the frames are deleted after movie.mp4 is renamed into place, and only then.
  std::string finish();

  std::int64_t frames() const { return next_; }
  std::int64_t skipped() const { return skipped_; }
  std::int64_t written() const;
  std::string frame_path(std::int64_t i) const;
  // The ffmpeg command that turns the frames into movie.mp4 (H.264, yuv420p, -crf of the options).
  std::string ffmpeg_line() const;

 private:
  struct Job {
    std::int64_t index;
    io::Image image;
  };
  void encoder_loop();
  void stop();
  void rethrow();

  Canvas& canvas_;
  FrameSinkOptions opt_;
  std::int64_t next_ = 0, skipped_ = 0, written_ = 0, in_flight_ = 0;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool closing_ = false;
  std::exception_ptr error_;
  std::vector<std::thread> encoders_;
};

// Path of an executable named `name` on PATH, or "".
std::string find_on_path(const std::string& name);

}  // namespace vb::render

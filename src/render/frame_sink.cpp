#include "render/frame_sink.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

extern char** environ;

namespace vb::render {

std::string find_on_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  if (!path) return "";
  std::string p = path;
  std::size_t start = 0;
  while (start <= p.size()) {
    const std::size_t end = p.find(':', start);
    const std::string dir = p.substr(start, end == std::string::npos ? std::string::npos : end - start);
    const std::string cand = (dir.empty() ? "." : dir) + "/" + name;
    if (::access(cand.c_str(), X_OK) == 0 && std::filesystem::is_regular_file(cand)) return cand;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return "";
}

FrameSink::FrameSink(Canvas& canvas, FrameSinkOptions opt) : canvas_(canvas), opt_(std::move(opt)) {
  check_movie_size(opt_.style.width, opt_.style.height);
  if (opt_.queue_depth < 1 || opt_.encoders < 1)
    throw Error("frame queue depth and encoder threads must be ≥ 1");
  if (!(opt_.fps > 0)) throw Error("movie frame rate must be positive");
  if (opt_.crf < 0 || opt_.crf > 51)
    throw Error("movie crf = " + std::to_string(opt_.crf) + " is outside 0 … 51");
  io::make_dirs(opt_.dir + "/frames");
  for (int i = 0; i < opt_.encoders; ++i) encoders_.emplace_back([this] { encoder_loop(); });
}

FrameSink::~FrameSink() {
  stop();
}

std::string FrameSink::frame_path(std::int64_t i) const {
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05lld.png", static_cast<long long>(i));
  return opt_.dir + "/frames/" + name;
}

std::int64_t FrameSink::written() const {
  std::lock_guard<std::mutex> lock(mu_);
  return written_;
}

void FrameSink::rethrow() {
  std::lock_guard<std::mutex> lock(mu_);
  if (error_) std::rethrow_exception(error_);
}

bool FrameSink::exists(std::int64_t i) const {
  return io::file_exists(frame_path(i));
}

void FrameSink::push(const ParticleView& p, const Underlay* u, double camera_x, std::int64_t index) {
  rethrow();
  if (index >= 0) next_ = index;
  const std::int64_t i = next_++;
  if (exists(i)) {
    ++skipped_;
    return;
  }
  io::Image img = render_movie_frame(canvas_, p, opt_.style, u, camera_x);
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [&] { return queue_.size() < static_cast<std::size_t>(opt_.queue_depth) || error_; });
  if (error_) std::rethrow_exception(error_);
  queue_.push_back({i, std::move(img)});
  ++in_flight_;
  cv_.notify_all();
}

void FrameSink::drain() {
  {
    std::unique_lock<std::mutex> lock(mu_);
    cv_.wait(lock, [&] { return in_flight_ == 0 || error_; });
  }
  rethrow();
}

void FrameSink::encoder_loop() {
  while (true) {
    Job job;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;
      job = std::move(queue_.front());
      queue_.pop_front();
      cv_.notify_all();
    }
    try {
      io::write_png(frame_path(job.index), job.image, io::PngOptions::movie());
      std::lock_guard<std::mutex> lock(mu_);
      ++written_;
      --in_flight_;
      cv_.notify_all();
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      error_ = std::current_exception();
      queue_.clear();
      cv_.notify_all();
      return;
    }
  }
}

void FrameSink::stop() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    closing_ = true;
  }
  cv_.notify_all();
  for (auto& t : encoders_)
    if (t.joinable()) t.join();
  encoders_.clear();
}

std::string FrameSink::ffmpeg_line() const {
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", opt_.fps);
  return std::string("ffmpeg -y -framerate ") + fps + " -i '" + opt_.dir +
         "/frames/frame_%05d.png' -c:v libx264 -pix_fmt yuv420p -crf " + std::to_string(opt_.crf) +
         " -movflags +faststart '" + opt_.dir + "/movie.mp4'";
}

std::string FrameSink::finish() {
  stop();
  rethrow();
  if (!opt_.make_movie || next_ == 0) return "";
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (ffmpeg.empty()) {
    std::printf("ffmpeg is not installed: %lld frames are in %s/frames; make the movie with\n  %s\n",
                static_cast<long long>(next_), opt_.dir.c_str(), ffmpeg_line().c_str());
    return "";
  }
  // Into a temporary name first, so an interrupted encode never leaves a truncated movie.mp4.
  const std::string out = opt_.dir + "/movie.mp4", tmp = out + ".part";
  char fps[32];
  std::snprintf(fps, sizeof fps, "%g", opt_.fps);
  const std::string crf = std::to_string(opt_.crf);
  std::vector<std::string> args = {"ffmpeg",     "-y",      "-loglevel", "error",
                                   "-framerate", fps,       "-i",        opt_.dir + "/frames/frame_%05d.png",
                                   "-c:v",       "libx264", "-pix_fmt",  "yuv420p",
                                   "-crf",       crf,       "-movflags", "+faststart",
                                   "-f",         "mp4",     tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw Error("cannot start " + ffmpeg + "; make the movie by hand: " + ffmpeg_line());
  int status = 0;
  if (::waitpid(pid, &status, 0) < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::filesystem::remove(tmp);
    throw Error("ffmpeg failed to encode " + out +
                " (is libx264 available?); the frames are kept; try: " + ffmpeg_line());
  }
  std::filesystem::rename(tmp, out);
  // Only now, with movie.mp4 in place: an interrupted or failed encode above keeps every frame.
  if (!opt_.keep_frames) {
    for (std::int64_t i = 0; i < next_; ++i) std::filesystem::remove(frame_path(i));
    std::error_code ec;
    std::filesystem::remove(opt_.dir + "/frames", ec);  // only if nothing else is in it
  }
  return out;
}

}  // namespace vb::render

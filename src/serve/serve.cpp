// `vibrobed serve`: a run folder or a live simulation in the browser (src/viewer does the work).
#include "serve/serve.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <tuple>

#include "core/error.hpp"
#include "core/frame_size.hpp"
#include "io/run_folder.hpp"
#include "pipeline/plan.hpp"
#include "pipeline/resolved.hpp"
#include "pipeline/run.hpp"
#include "scene/load.hpp"
#include "serve/serve_live.hpp"
#include "viewer/server.hpp"
#include "viewer/session.hpp"
#include "viewer/viewer.hpp"

namespace vb::serve {
namespace {

std::atomic<bool> g_stop{false}, g_signalled{false};
extern "C" void on_stop_signal(int) {
  g_signalled = true;
  g_stop = true;
}

void parse_size(const std::string& s, int& w, int& h) {
  const auto size = parse_frame_size(s);
  if (!size) throw Error("--size " + s + " is not WIDTHxHEIGHT, e.g. 1280x800");
  std::tie(w, h) = *size;
  if (w < 320 || h < 240 || w > viewer::kMaxViewSide || h > viewer::kMaxViewSide)
    throw Error("--size " + s + " is out of range: 320x240 to 4096x4096");
}

// The live simulation of a scene (a file, or the built-in default): its checks before any work, statistics
// on, the cached reference for the Δ maps when there is one.
std::unique_ptr<LiveSource> live_source(const ServeOptions& o) {
  if (!o.target.empty() && !std::filesystem::exists(o.target))
    throw Error(o.target + " does not exist: give a run folder (with fields/) or a scene file");
  scene::SceneDef s =
      pipeline::load_scene(o.target.empty() ? std::nullopt : std::optional<std::string>(o.target), o.sets);
  if (o.seconds) scene::apply_flag(s, "--seconds", "run.seconds", *o.seconds);
  if (!s.stats_enabled) {
    std::printf("vibrobed serve: statistics switched on for the live view (stats.enabled = true)\n");
    s.stats_enabled = true;
  }
  const std::string dir = o.out.empty() ? "out/" + s.name : o.out;
  io::check_out_folder(dir, o.out.empty() ? "the run folder" : "--out");
  // The Δ maps need a no-intruder reference: the one `vibrobed run` caches for this bed, when there is one.
  if (s.stats_reference.empty() && s.intruder_count() > 0) {
    const std::filesystem::path parent = std::filesystem::path(dir).parent_path();
    const std::string root = parent.empty() ? std::string(".") : parent.string();
    const pipeline::ReferencePlan rp =
        pipeline::reference_plan(pipeline::fit_blocks_to_length(s, nullptr), root);
    if (rp.cached_cycles > 0) {
      s.stats_reference = rp.dir;
      std::printf("vibrobed serve: Δ maps against the cached reference %s (%lld cycles)\n", rp.dir.c_str(),
                  static_cast<long long>(rp.cached_cycles));
    }
  }
  s.outputs = {};  // the viewer is the output; [[figure]]/[[movie]] sections are for vibrobed run
  pipeline::RunOptions ro;
  ro.resume = o.resume;
  if (!o.resume && std::filesystem::exists(dir + "/checkpoint/state.ckpt"))
    throw Error(dir +
                " already holds a run: continue it live with --resume, show its saved fields with "
                "vibrobed serve " +
                dir + ", or choose another --out");
  return std::make_unique<LiveSource>(s, dir, ro, o.stats_seconds, o.paused);
}

// Serves until Ctrl-C, kill or a closed terminal (SIGHUP), which stop the server and the run with its
// checkpoint; returns the command's status.
int serve_until_stopped(viewer::Session& session, viewer::Server& server, LiveSource* live,
                        const ServeOptions& o) {
  // Installed before the run starts, so that none of the signals kills it first.
  g_stop = false;
  g_signalled = false;
  for (const int sig : {SIGINT, SIGTERM, SIGHUP}) std::signal(sig, on_stop_signal);
  if (live) live->start();
  std::thread watcher([&] {
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    server.stop();
  });
  server.run();
  g_stop = true;
  watcher.join();
  int rc = 0;
  if (live) {
    live->stop();
    rc = live->exit_status();
    if (rc == 130 || !live->finished())
      std::printf(
          "vibrobed serve: stopped; checkpoint in %s/checkpoint; continue with vibrobed serve %s --out %s "
          "--resume\n",
          session.source().dir().c_str(), o.target.empty() ? "" : o.target.c_str(),
          session.source().dir().c_str());
  }
  session.stop();
  std::printf("vibrobed serve: stopped\n");
  // Stopped by a signal: 130, as `vibrobed run` (unless the run failed: its own status).
  if (g_signalled && (rc == 0 || rc == 130)) return 130;
  return rc == 130 ? 0 : rc;
}

}  // namespace

int serve_command(const ServeOptions& o) {
  viewer::ViewState initial;
  if (!o.view.empty()) initial = viewer::read_view(o.view);
  if (o.view.empty() || o.size != "1280x800") parse_size(o.size, initial.width, initial.height);

  const bool is_dir = !o.target.empty() && std::filesystem::is_directory(o.target);
  std::unique_ptr<viewer::Source> source;
  LiveSource* live = nullptr;
  if (is_dir) {
    if (!o.sets.empty() || o.resume || o.seconds || !o.out.empty())
      throw Error("--set, --out, --resume and --seconds are for a live scene; " + o.target +
                  " is a run folder, shown as it is");
    source = std::make_unique<viewer::RunDirSource>(o.target);
  } else {
    std::unique_ptr<LiveSource> l = live_source(o);
    live = l.get();
    source = std::move(l);
  }

  // Saved views and exports go into the run folder unless --save-to names another: a folder the viewer cannot
  // write is refused now, not at the first Save view (a live run writes its own folder anyway).
  if (!o.save_to.empty())
    viewer::check_save_folder(o.save_to, "--save-to");
  else if (is_dir)
    viewer::check_save_folder(o.target, "");
  viewer::Session session(std::move(source), initial, true, o.save_to);
  session.start();
  viewer::ServerOptions so;
  so.host = o.host;
  so.port = o.port;
  so.allow_remote = o.allow_remote;
  viewer::Server server(session, so);
  server.bind();
  if (!viewer::is_loopback(o.host))
    std::fprintf(
        stderr,
        "vibrobed serve: WARNING: listening on %s, reachable from other machines; anyone who can reach "
        "it can steer the view and write views and exports into %s\n",
        o.host.c_str(), o.save_to.empty() ? session.source().dir().c_str() : o.save_to.c_str());
  std::printf("vibrobed serve: %s\n  open %s in a browser (Ctrl-C stops%s)\n  renderer: %s\n  saves to %s\n",
              session.source().label().c_str(), server.url().c_str(),
              live ? "; the run writes its checkpoint" : "", session.state().value("renderer", "").c_str(),
              (o.save_to.empty() ? session.source().dir() : o.save_to).c_str());
  std::fflush(stdout);
  return serve_until_stopped(session, server, live, o);
}

}  // namespace vb::serve

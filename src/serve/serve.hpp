#pragma once
// `vibrobed serve [DIR | SCENE]`: the interactive viewer in a browser, over a run folder's saved fields or a
// live simulation of a scene.
#include <optional>
#include <string>
#include <vector>

namespace vb::serve {

struct ServeOptions {
  std::string target;  // a run folder with fields/, or a scene file; empty: the built-in scene, live
  std::string host = "127.0.0.1";
  int port = 8080;
  bool allow_remote = false;
  std::string size = "1280x800";
  std::string view;                    // a view.toml to start from
  std::string save_to;                 // where Save view and Export write ("": the run folder)
  std::vector<std::string> sets;       // live: scene overrides
  std::string out;                     // live: the run folder (default out/<scene name>)
  bool resume = false;                 // live: continue the run in --out
  std::optional<std::string> seconds;  // live: measured simulated seconds, as typed (checked as run.seconds)
  bool paused = false;                 // live: start with the simulation paused
  double stats_seconds = 1;            // live: wall seconds between analyses shown (at least)
};
int serve_command(const ServeOptions& o);

}  // namespace vb::serve

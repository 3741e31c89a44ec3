#include "io/run_folder.hpp"

#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"

namespace vb::io {
namespace fs = std::filesystem;
namespace {

bool present(const fs::path& p) {
  std::error_code ec;
  return fs::symlink_status(p, ec).type() != fs::file_type::not_found && !ec;
}

// The path with every folder that exists resolved (links, "..", "."), the rest appended as written.
fs::path resolved(const std::string& path) {
  std::error_code ec;
  fs::path p = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::path(path).lexically_normal() : p;
}

}  // namespace

bool is_run_folder(const std::string& dir) {
  const fs::path d(dir);
  return present(d / "run.lock") || present(d / "summary.json") || present(d / "checkpoint");
}

void check_printable(const std::string& text, const std::string& where) {
  for (const char c : text)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
      throw Error(where + " holds a control character (byte " +
                  std::to_string(static_cast<unsigned char>(c)) + "): use a name of printable characters");
}

void check_out_folder(const std::string& dir, const std::string& what) {
  check_printable(dir, what + " " + dir);
  std::error_code ec;
  const fs::file_status st = fs::status(dir, ec);
  if (st.type() == fs::file_type::not_found) return;
  if (st.type() != fs::file_type::directory)
    throw Error(what + " " + dir + " is not a folder: give a new folder or a run folder");
  if (fs::is_empty(dir, ec) || is_run_folder(dir)) return;
  throw Error(what + " " + dir +
              " is not a vibrobed run folder (it holds other files and no run.lock, summary.json or "
              "checkpoint/): vibrobed writes only into a new or empty folder or one of its own runs; "
              "choose another " +
              (what.rfind("--", 0) == 0 ? what : std::string("folder")) + ", e.g. " +
              (fs::path(dir).lexically_normal() == "/"
                   ? std::string("out/run")
                   : (fs::path(dir) / "run").lexically_normal().string()));
}

void check_output_file(const std::string& path, const std::string& what,
                       const std::vector<std::string>& inputs) {
  check_printable(path, what + " " + path);
  for (const auto& in : inputs)
    if (same_file(path, in) || resolved(path) == resolved(in))
      throw Error(what + " " + path + " is also an input (" + in +
                  "); it would overwrite it: write elsewhere");
  const fs::path p = resolved(path);
  const fs::path parent = p.parent_path();
  const std::string name = p.filename().string();
  if (is_run_folder(parent.string()) && (name == "summary.json" || name == "scene.toml" ||
                                         name == "plan.json" || name == "run.lock" || name == "log.csv"))
    throw Error(what + " " + path + " is the run's own " + name + " (in " + parent.string() +
                "); it would be overwritten: write elsewhere, e.g. " + (parent / "figures").string() + "/");
  for (fs::path up = parent; !up.empty() && up != up.root_path(); up = up.parent_path()) {
    const std::string n = up.filename().string();
    if ((n == "fields" || n == "checkpoint") && is_run_folder(up.parent_path().string()))
      throw Error(what + " " + path + " lies in " + up.string() + ", which holds the run's " + n +
                  " (its inputs); write elsewhere, e.g. " + (up.parent_path() / "figures").string() + "/");
  }
}

}  // namespace vb::io

// The viewer's writes: Save view, Export figure, Export frames, each capped (kMaxSaved, kMaxSavedBytes), and
// the check before serving that the folder they go to can be written.
#include <unistd.h>

#include <cstdio>
#include <filesystem>

#include "core/error.hpp"
#include "io/atomic_file.hpp"
#include "io/png.hpp"
#include "viewer/viewer.hpp"

namespace vb::viewer {

std::string Viewer::next_path(const std::string& folder, const std::string& stem,
                              const std::string& ext) const {
  io::make_dirs(folder);
  // What the viewer may write is capped, so that no client (a script, a stuck button) fills the disk.
  std::size_t entries = 0;
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(folder, ec);
       !ec && it != std::filesystem::recursive_directory_iterator(); it.increment(ec)) {
    if (it.depth() == 0) ++entries;
    if (it->is_regular_file(ec)) bytes += it->file_size(ec);
  }
  if (entries >= kMaxSaved || bytes >= kMaxSavedBytes)
    throw Error(folder + " holds " + std::to_string(entries) + " entries (" + std::to_string(bytes >> 20) +
                " MB), the viewer's cap (" + std::to_string(kMaxSaved) + " entries, " +
                std::to_string(kMaxSavedBytes >> 20) + " MB): move some away to save more");
  for (std::size_t i = 1; i <= kMaxSaved; ++i) {
    char b[32];
    std::snprintf(b, sizeof b, "%03zu", i);
    const std::string p = folder + "/" + stem + b + ext;
    if (!std::filesystem::exists(p)) return p;
  }
  throw Error(folder + " has no free name below " + stem + std::to_string(kMaxSaved) + ext +
              ": move some away");
}

void check_save_folder(const std::string& dir, const std::string& flag) {
  const std::string fix = flag.empty() ? "give --save-to FOLDER to save views and exports elsewhere"
                                       : "choose a folder you can write for " + flag;
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir))
    throw Error((flag.empty() ? "" : flag + " ") + dir + " cannot be made (" +
                (ec ? ec.message() : "not a folder") + "): " + fix);
  // A file made and removed: what Save view does, whatever the permission bits, ACLs or a read-only mount
  // say.
  const std::string probe = dir + "/.vibrobed_write_check_" + std::to_string(::getpid());
  if (std::FILE* f = std::fopen(probe.c_str(), "wb")) {
    std::fclose(f);
    std::filesystem::remove(probe, ec);
    return;
  }
  throw Error((flag.empty() ? "" : flag + " ") + dir +
              " is not writable (a read-only campaign folder?); the viewer saves its views and exports "
              "there: " +
              fix);
}

std::string Viewer::save_view() {
  const std::string text = view_to_toml(view_);
  const std::string numbered = next_path(dir_ + "/views", "view_", ".toml");
  io::write_file_atomic(numbered, text);
  const std::string latest = dir_ + "/view.toml";
  io::write_file_atomic(latest, text);
  message_ =
      "saved " + latest + " (and " + numbered + "); replay: vibrobed render " + dir_ + " --view " + latest;
  return latest;
}

std::string Viewer::export_figure() {
  const io::Image img = view_image();
  const std::string path = next_path(dir_ + "/exports", "view_", ".png");
  io::write_png(path, img);
  io::write_file_atomic(path.substr(0, path.size() - 4) + ".toml", view_to_toml(view_));
  message_ = "exported " + path;
  return path;
}

std::vector<std::string> Viewer::export_frames() {
  if (!fields_) throw Error("no fields to draw yet");
  const Available a = available(*fields_, view_);
  if (a.slices <= 0) throw Error("no field to export");
  const std::string folder = next_path(dir_ + "/exports", "frames_", "");
  io::make_dirs(folder);
  std::vector<std::string> out;
  ViewState v = view_;
  for (int k = 0; k < a.slices; ++k) {
    v.slice = k;
    char b[32];
    std::snprintf(b, sizeof b, "/slice_%02d.png", k);
    io::write_png(folder + b, render_view(canvas_, *fields_, v, particles_, status_line()));
    out.push_back(folder + b);
  }
  io::write_file_atomic(folder + "/view.toml", view_to_toml(view_));
  message_ = "exported " + std::to_string(out.size()) + " frames to " + folder;
  return out;
}

}  // namespace vb::viewer

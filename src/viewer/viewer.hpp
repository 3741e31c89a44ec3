#pragma once
// The interactive viewer without any transport: a view, an ImGui control panel drawn into the same frame,
// input fed to ImGui one transition per UI frame (so a click that arrives as down+up in one request still
// clicks), pointer drags and the wheel on the map moving the camera. The server (server.hpp) and the
// scripted-input test drive the same object. Single-threaded: call it from the thread that owns the Canvas.
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "render/canvas.hpp"
#include "render/field_set.hpp"
#include "render/particle_view.hpp"
#include "viewer/input.hpp"
#include "viewer/plot_pane.hpp"
#include "viewer/view_frame.hpp"
#include "viewer/view_state.hpp"
#include "viewer/view_url.hpp"

namespace vb::viewer {

// The most the viewer writes into each of DIR/views and DIR/exports (a frame set counts as one entry).
constexpr std::size_t kMaxSaved = 200;
constexpr std::uintmax_t kMaxSavedBytes = std::uintmax_t{512} << 20;

// Checks, before a viewer starts, that it can write its saved views and exports into `dir` (made when
// missing): throws vb::Error naming the folder and the fix (`flag`: how the user chose it, "" for the run
// folder itself, whose fix is --save-to).
void check_save_folder(const std::string& dir, const std::string& flag);

// What a live simulation shows in the panel and lets the panel control.
struct LiveControls {
  bool running = false;
  std::vector<std::string> lines;  // status: simulated time, cycles, samples, headline numbers ± errors
  std::function<void(bool)> set_running;  // the panel's Run / Pause button
};

// The probe (view_frame.hpp) under frame pixel (px, py) of a frame whose panel covered `panel` (px; empty:
// no panel): not over the map where the panel is. And as the JSON GET /api/probe answers (lengths in mm, NaN
// as null).
Probe probe_frame(const render::FieldSet& fs, const ViewState& v, const render::Rect& panel, double px,
                  double py);
nlohmann::json probe_json(const Probe& p);

class Viewer {
 public:
  // `dir`: where Save view and Export write (DIR/view.toml, DIR/views/, DIR/exports/): the run folder, or
  // the folder `serve --save-to` names.
  Viewer(render::Canvas& canvas, ViewState initial, std::string dir, std::string source_label);

  // New fields (a live run's latest analysis); the view moves onto a field that exists.
  void set_fields(std::shared_ptr<const render::FieldSet> fs);
  // The live bed (null: none); must stay valid until the next call or frame.
  void set_particles(const render::ParticleView* p) { particles_ = p; }
  void set_live(LiveControls c) {
    live_ = std::move(c);
    live_on_ = true;
  }
  void set_panel(bool on) { panel_ = on; }
  bool panel_on() const { return panel_; }
  // The line-plot pane in the panel's column (drawn only with the panel).
  void set_plot(bool on) { plot_ = on; }
  bool plot_on() const { return plot_; }

  // The view as a shared address holds it (view_url.hpp), and an address's query applied; throws vb::Error
  // (the key, its value, what is allowed) and leaves the view as it was when the query is bad.
  UrlView url_view() const { return {view_, panel_, plot_}; }
  void apply_query(const QueryPairs& query);

  // Runs the events through the UI. Each button or key transition ends a UI frame.
  void apply(const std::vector<InputEvent>& events);
  // Advances playback by `seconds` of wall time; true when the slice changed.
  bool tick(double seconds);

  io::Image frame();       // the view with the panel
  io::Image view_image();  // the view alone: what `vibrobed render DIR --view` gives for state()

  // The actions of the panel's buttons, also callable directly. Each returns what it wrote.
  std::string save_view();
  std::string export_figure();
  std::vector<std::string> export_frames();

  const std::shared_ptr<const render::FieldSet>& fields() const { return fields_; }
  // What the map shows under (px, py) of the last frame (probe_frame); throws vb::Error without fields.
  Probe probe(double px, double py) const;
  const ViewState& state() const { return view_; }
  ViewState& state() { return view_; }
  bool playing() const { return playing_; }
  void set_playing(bool p) { playing_ = p; }
  const std::string& message() const { return message_; }
  // The panel's rectangle in the last frame (px): its column at the left of the frame (and the plot pane's
  // below it, when on); right of it the frame is the view drawn with that inset (render_view).
  render::Rect panel_rect() const { return panel_rect_; }
  std::uint64_t frames_drawn() const { return frames_; }
  nlohmann::json state_json() const;

 private:
  void ui_frame();
  void feed_input();
  void note(const char* id);
  void panel();
  void panel_field();
  void panel_slice(float font);
  void panel_colour_and_layers();
  void panel_actions();
  void pointer_on_map();
  void request(int action) { pending_action_ = action; }
  void run_pending_action();
  std::string status_line() const;
  // The panel's column (px; 0 without the panel): the map is drawn right of it.
  float inset() const { return panel_ ? panel_column(view_.width) : 0; }
  // The plot pane: the bottom of the panel's column.
  render::Rect plot_rect() const;
  // The next free numbered name in `folder`; throws vb::Error once the folder holds kMaxSaved entries or
  // kMaxSavedBytes (views/ and exports/ each).
  std::string next_path(const std::string& folder, const std::string& stem, const std::string& ext) const;

  render::Canvas& canvas_;
  ViewState view_;
  std::string dir_, source_;
  std::shared_ptr<const render::FieldSet> fields_;
  const render::ParticleView* particles_ = nullptr;
  LiveControls live_;
  bool live_on_ = false;
  bool panel_ = true;
  bool plot_ = false;
  PlotPane plot_pane_;  // what the last frame's plot pane showed
  bool playing_ = false;
  float play_rate_ = 10;  // slices per wall second
  double play_clock_ = 0;
  bool dragging_ = false;
  int pending_action_ = 0;
  bool style_set_ = false;
  std::string message_;
  ViewGeometry geo_;
  render::Rect panel_rect_;
  std::uint64_t frames_ = 0;
  std::map<std::string, render::Rect> widgets_;  // where each control was in the last UI frame (px)
  // The input state ImGui sees (legacy 1.86 API: positions, buttons and keys are levels, not events).
  float mouse_x_ = -1, mouse_y_ = -1;
  bool mouse_down_[3] = {false, false, false};
  float wheel_ = 0;
  std::vector<int> keys_down_;
  std::string chars_;
  bool ctrl_ = false, shift_ = false, alt_ = false;
};

}  // namespace vb::viewer

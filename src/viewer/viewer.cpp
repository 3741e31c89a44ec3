#include "viewer/viewer.hpp"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.hpp"
#include "core/field_names.hpp"
#include "render/figure.hpp"
#include "viewer/plot_pane.hpp"

namespace vb::viewer {
namespace {

// Our key indices into ImGui's KeysDown[512] (legacy 1.86 input): ImGuiKey_X + 1.
struct KeyName {
  const char* dom;  // KeyboardEvent.key
  int imgui;
};
constexpr KeyName kKeys[] = {{"Tab", ImGuiKey_Tab},
                             {"ArrowLeft", ImGuiKey_LeftArrow},
                             {"ArrowRight", ImGuiKey_RightArrow},
                             {"ArrowUp", ImGuiKey_UpArrow},
                             {"ArrowDown", ImGuiKey_DownArrow},
                             {"PageUp", ImGuiKey_PageUp},
                             {"PageDown", ImGuiKey_PageDown},
                             {"Home", ImGuiKey_Home},
                             {"End", ImGuiKey_End},
                             {"Insert", ImGuiKey_Insert},
                             {"Delete", ImGuiKey_Delete},
                             {"Backspace", ImGuiKey_Backspace},
                             {" ", ImGuiKey_Space},
                             {"Enter", ImGuiKey_Enter},
                             {"Escape", ImGuiKey_Escape},
                             {"a", ImGuiKey_A},
                             {"c", ImGuiKey_C},
                             {"v", ImGuiKey_V},
                             {"x", ImGuiKey_X},
                             {"y", ImGuiKey_Y},
                             {"z", ImGuiKey_Z}};

int key_index(const std::string& dom) {
  std::string k = dom;
  if (k.size() == 1) k[0] = static_cast<char>(std::tolower(static_cast<unsigned char>(k[0])));
  for (const auto& n : kKeys)
    if (k == n.dom) return n.imgui + 1;
  return -1;  // not a key ImGui needs (modifiers arrive as flags)
}

const char* kFrameLabels[] = {"lab frame", "1 intruder", "2 intruders"};
const char* kColormaps[] = {"auto", "viridis", "coolwarm", "gray"};

enum Action { kNone = 0, kSaveView, kExportFigure, kExportFrames };

}  // namespace

Viewer::Viewer(render::Canvas& canvas, ViewState initial, std::string dir, std::string source_label)
    : canvas_(canvas), view_(std::move(initial)), dir_(std::move(dir)), source_(std::move(source_label)) {
  if (view_.width < 64 || view_.height < 64 || view_.width > kMaxViewSide || view_.height > kMaxViewSide)
    throw Error("view size " + std::to_string(view_.width) + "×" + std::to_string(view_.height) +
                " is not allowed (64–" + std::to_string(kMaxViewSide) + " px a side)");
}

void Viewer::set_fields(std::shared_ptr<const render::FieldSet> fs) {
  fields_ = std::move(fs);
  if (fields_) settle_on_field(*fields_, view_);
}

void Viewer::apply_query(const QueryPairs& query) {
  UrlView u = url_view();
  apply_view_query(u, query, fields_.get());
  view_ = u.view;
  panel_ = u.panel;
  plot_ = u.plot;
  if (fields_) settle_on_field(*fields_, view_);
}

void Viewer::feed_input() {
  canvas_.overlay().make_current();
  ImGuiIO& io = ImGui::GetIO();
  for (const auto& k : kKeys) io.KeyMap[k.imgui] = k.imgui + 1;
  io.MousePos = mouse_x_ < 0 ? ImVec2(-FLT_MAX, -FLT_MAX) : ImVec2(mouse_x_, mouse_y_);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = mouse_down_[b];
  io.MouseWheel = wheel_;
  wheel_ = 0;
  std::fill(std::begin(io.KeysDown), std::end(io.KeysDown), false);
  for (int k : keys_down_) io.KeysDown[k] = true;
  io.KeyCtrl = ctrl_;
  io.KeyShift = shift_;
  io.KeyAlt = alt_;
  if (!chars_.empty()) io.AddInputCharactersUTF8(chars_.c_str());
  chars_.clear();
  if (!style_set_) {
    ImGui::StyleColorsLight();
    ImGuiStyle& st = ImGui::GetStyle();
    st.WindowRounding = 4;
    st.FrameRounding = 3;
    st.Colors[ImGuiCol_WindowBg].w = 0.94f;
    style_set_ = true;
  }
}

void Viewer::ui_frame() {
  feed_input();
  canvas_.overlay().begin(view_.width, view_.height);
  if (panel_) panel();
  pointer_on_map();
  canvas_.overlay().discard();
  run_pending_action();
}

void Viewer::apply(const std::vector<InputEvent>& events) {
  // ImGui 1.86 reads input as levels once per frame: a frame must see each button or key transition on its
  // own (and the pointer where the transition happened), else a down+up within one request never clicks.
  bool pending = false, transition = false;
  auto flush = [&] {
    if (pending) ui_frame();
    pending = transition = false;
  };
  for (const InputEvent& e : events) {
    const bool is_transition = e.type != EventType::move;
    if (pending && (is_transition || transition)) flush();
    // A press, release or wheel where the pointer was not: ImGui must see the pointer arrive first (it finds
    // the hovered widget from the previous frame's layout and position).
    const bool positioned =
        e.type == EventType::down || e.type == EventType::up || e.type == EventType::wheel;
    if (positioned && (e.x != mouse_x_ || e.y != mouse_y_)) {
      mouse_x_ = e.x, mouse_y_ = e.y;
      pending = true;
      flush();
    }
    ctrl_ = e.ctrl;
    shift_ = e.shift;
    alt_ = e.alt;
    switch (e.type) {
      case EventType::move:
        mouse_x_ = e.x, mouse_y_ = e.y;
        break;
      case EventType::down:
      case EventType::up:
        mouse_x_ = e.x, mouse_y_ = e.y;
        mouse_down_[e.button] = e.type == EventType::down;
        break;
      case EventType::wheel:
        mouse_x_ = e.x, mouse_y_ = e.y;
        wheel_ += e.dy;
        break;
      case EventType::key_down:
      case EventType::key_up: {
        const int k = key_index(e.key);
        if (k < 0) break;
        keys_down_.erase(std::remove(keys_down_.begin(), keys_down_.end(), k), keys_down_.end());
        if (e.type == EventType::key_down) keys_down_.push_back(k);
        break;
      }
      case EventType::text:
        chars_ += e.text;
        break;
    }
    pending = true;
    transition = is_transition;
  }
  flush();
}

bool Viewer::tick(double seconds) {
  if (!playing_ || !fields_) return false;
  const Available a = available(*fields_, view_);
  if (a.slices <= 0) return false;
  play_clock_ += seconds * play_rate_;
  const int steps = static_cast<int>(std::floor(play_clock_));
  if (steps <= 0) return false;
  play_clock_ -= steps;
  view_.slice = (view_.slice + steps) % a.slices;
  return true;
}

void Viewer::note(const char* id) {
  const ImVec2 a = ImGui::GetItemRectMin(), b = ImGui::GetItemRectMax();
  widgets_[id] = {a.x, a.y, b.x - a.x, b.y - a.y};
}

void Viewer::panel() {
  ImGuiIO& io = ImGui::GetIO();
  const float font = std::clamp(std::round(view_.height / 50.0f), 11.0f, 15.0f);
  const float column = panel_column(view_.width);
  // The overlay bakes 11, 13, 15, … px; widgets use the one nearest the frame's scale.
  ImFont* f = io.Fonts->Fonts[std::min(font >= 15 ? 2 : font >= 13 ? 1 : 0, io.Fonts->Fonts.Size - 1)];
  ImGui::PushFont(f);
  // Docked: the column left of the map, its whole height less the plot pane's (plot_rect).
  ImGui::SetNextWindowPos(ImVec2(0, 0), ImGuiCond_Always);
  ImGui::SetNextWindowSize(ImVec2(column, plot_ ? plot_rect().y : static_cast<float>(view_.height)),
                           ImGuiCond_Always);
  ImGui::Begin("vibrobed view", nullptr,
               ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse |
                   ImGuiWindowFlags_NoSavedSettings);
  ImGui::PushItemWidth(std::min(11 * f->FontSize, column - 7.5f * f->FontSize));
  ImGui::TextUnformatted(source_.c_str());
  if (!fields_) {
    ImGui::TextUnformatted("waiting for the first statistics…");
  } else {
    panel_field();
    panel_slice(f->FontSize);
    ImGui::Separator();
    panel_colour_and_layers();
    ImGui::TextDisabled("drag: pan  wheel: zoom  ←/→: slice");
  }
  panel_actions();
  ImGui::PopItemWidth();
  panel_rect_ = {0, 0, column, static_cast<float>(view_.height)};  // the whole column, the plot pane's too
  ImGui::End();
  ImGui::PopFont();
}

// Frame, quantity, bin: each change settles the view on a field that exists.
void Viewer::panel_field() {
  const Available a = available(*fields_, view_);
  for (int fr : a.frames) {
    if (fr != a.frames.front()) ImGui::SameLine();
    if (ImGui::RadioButton(kFrameLabels[fr], view_.intruders == fr)) {
      view_.intruders = fr;
      settle_on_field(*fields_, view_);
    }
    note(("frame" + std::to_string(fr)).c_str());
  }
  bool first = true;
  for (const std::string& q : fields::quantities()) {
    if (std::find(a.quantities.begin(), a.quantities.end(), q) == a.quantities.end()) continue;
    if (!first) ImGui::SameLine();
    first = false;
    if (ImGui::RadioButton(fields::quantity_label(q).c_str(), view_.quantity == q)) {
      view_.quantity = q;
      settle_on_field(*fields_, view_);
    }
    note(("quantity_" + q).c_str());
  }
  if (view_.intruders == 2 && !a.bins.empty()) {
    const double d = fields_->attr("intruder_diameter_m", 6e-3);
    char cur[48];
    std::snprintf(cur, sizeof cur, "%d–%d D", view_.bin, view_.bin + 1);
    if (ImGui::BeginCombo("separation", cur)) {
      for (int b : a.bins) {
        char item[48];
        std::snprintf(item, sizeof item, "%d–%d D (%.0f–%.0f mm)", b, b + 1, b * d * 1e3, (b + 1) * d * 1e3);
        if (ImGui::Selectable(item, b == view_.bin)) {
          view_.bin = b;
          settle_on_field(*fields_, view_);
        }
      }
      ImGui::EndCombo();
    }
    note("bin");
  }
}

// The phase slice: slider, play and its rate.
void Viewer::panel_slice(float font) {
  const Available now = available(*fields_, view_);
  if (now.slices > 0) {
    const float slider_w = ImGui::CalcItemWidth();
    ImGui::SliderInt("phase slice", &view_.slice, 0, now.slices - 1);
    note("slice");
    const render::Rect& r = widgets_["slice"];
    widgets_["slice_frame"] = {r.x, r.y, slider_w, r.h};  // the slider itself, without its label
    view_.slice = std::clamp(view_.slice, 0, now.slices - 1);
    ImGui::TextUnformatted(render::phase_text(view_.slice, now.slices).c_str());
    ImGui::SameLine();
    if (ImGui::Button(playing_ ? "Pause" : "Play")) playing_ = !playing_;
    note("play");
    ImGui::SameLine();
    ImGui::PushItemWidth(5 * font);
    ImGui::SliderFloat("slices/s", &play_rate_, 1, 60, "%.0f");
    ImGui::PopItemWidth();
  }
}

void Viewer::panel_colour_and_layers() {
  int cm = 0;
  for (int i = 0; i < 4; ++i)
    if (view_.colormap == kColormaps[i]) cm = i;
  if (ImGui::Combo("colormap", &cm, kColormaps, 4)) view_.colormap = kColormaps[cm];
  note("colormap");
  if (ImGui::Checkbox("auto limits", &view_.auto_limits) && !view_.auto_limits) {
    view_.limit_lo = geo_.limits.lo;
    view_.limit_hi = geo_.limits.hi;
  }
  note("auto_limits");
  ImGui::SameLine();
  ImGui::Checkbox("smooth", &view_.smooth);
  note("smooth");
  if (!view_.auto_limits) {
    ImGui::InputDouble("low", &view_.limit_lo, 0, 0, "%.4g");
    note("limit_lo");
    ImGui::InputDouble("high", &view_.limit_hi, 0, 0, "%.4g");
    note("limit_hi");
    if (!(view_.limit_hi > view_.limit_lo))
      view_.limit_hi = view_.limit_lo + std::max(1e-9, std::fabs(view_.limit_lo));
  }
  ImGui::Checkbox("field", &view_.show_field);
  note("layer_field");
  ImGui::SameLine();
  ImGui::Checkbox(particles_ ? "particles" : "intruders", &view_.show_disks);
  note("layer_disks");
  ImGui::SameLine();
  ImGui::Checkbox("shock arrow", &view_.show_arrows);
  note("layer_arrows");
  if (ImGui::Button("Fit view")) view_.camera_width = 0;
  note("fit");
  ImGui::SameLine();
  ImGui::Checkbox("line plot", &plot_);
  note("plot");
}

// A live run's control and status; Save view and the exports, and what the last of them said.
void Viewer::panel_actions() {
  if (live_on_) {
    ImGui::Separator();
    if (ImGui::Button(live_.running ? "Pause simulation" : "Run simulation")) {
      live_.running = !live_.running;
      if (live_.set_running) live_.set_running(live_.running);
    }
    note("simulation");
    for (const auto& l : live_.lines) ImGui::TextUnformatted(l.c_str());
  }
  ImGui::Separator();
  if (ImGui::Button("Save view")) request(kSaveView);
  note("save_view");
  ImGui::SameLine();
  if (ImGui::Button("Export figure")) request(kExportFigure);
  note("export_figure");
  ImGui::SameLine();
  if (ImGui::Button("Export frames")) request(kExportFrames);
  note("export_frames");
  if (!message_.empty()) {
    ImGui::PushTextWrapPos(0);  // at the column's edge
    ImGui::TextUnformatted(message_.c_str());
    ImGui::PopTextWrapPos();
  }
}

void Viewer::pointer_on_map() {
  if (!fields_) return;
  const Field* f = fields_->find(view_.field_name());
  if (!f) return;
  ImGuiIO& io = ImGui::GetIO();
  const render::Rect mr = map_rect(view_.width, view_.height, inset());
  const render::View w = camera_window(*f, view_, mr);
  const ImVec2 m = io.MousePos;
  const bool over_map =
      m.x >= mr.x && m.x < mr.right() && m.y >= mr.y && m.y < mr.bottom() && !io.WantCaptureMouse;
  auto resolve_camera = [&] {
    if (view_.camera_width > 0) return;
    view_.camera_x = 0.5 * (w.x0 + w.x1);
    view_.camera_z = 0.5 * (w.z0 + w.z1);
    view_.camera_width = w.x1 - w.x0;
  };
  if (ImGui::IsMouseClicked(0) && over_map) dragging_ = true;
  if (dragging_ && (io.MouseDelta.x != 0 || io.MouseDelta.y != 0)) {
    resolve_camera();
    const double m_per_px = view_.camera_width / mr.w;
    view_.camera_x -= io.MouseDelta.x * m_per_px;
    view_.camera_z += io.MouseDelta.y * m_per_px;
  }
  if (!io.MouseDown[0]) dragging_ = false;
  if (io.MouseWheel != 0 && over_map) {
    resolve_camera();
    // Zoom about the point under the pointer: it stays where it is.
    const double wx = w.x0 + (m.x - mr.x) / mr.w * (w.x1 - w.x0);
    const double wz = w.z1 - (m.y - mr.y) / mr.h * (w.z1 - w.z0);
    const double factor = std::clamp(std::pow(0.85, static_cast<double>(io.MouseWheel)),
                                     1e-4 / view_.camera_width, 10.0 / view_.camera_width);
    view_.camera_width *= factor;
    view_.camera_x = wx + (view_.camera_x - wx) * factor;
    view_.camera_z = wz + (view_.camera_z - wz) * factor;
  }
  if (!io.WantCaptureKeyboard) {
    const int slices = static_cast<int>(f->axes[0].size());
    if (ImGui::IsKeyPressed(io.KeyMap[ImGuiKey_LeftArrow])) view_.slice = (view_.slice + slices - 1) % slices;
    if (ImGui::IsKeyPressed(io.KeyMap[ImGuiKey_RightArrow])) view_.slice = (view_.slice + 1) % slices;
    if (ImGui::IsKeyPressed(io.KeyMap[ImGuiKey_Space], false)) playing_ = !playing_;
  }
}

void Viewer::run_pending_action() {
  const int a = pending_action_;
  pending_action_ = kNone;
  try {
    if (a == kSaveView) save_view();
    if (a == kExportFigure) export_figure();
    if (a == kExportFrames) export_frames();
  } catch (const Error& e) {
    message_ = std::string("failed: ") + e.what();
  }
}

io::Image Viewer::frame() {
  // ImGui sizes an auto-resizing window over its first two frames: settle the panel before anyone sees (or
  // clicks) it.
  if (frames_ == 0 && panel_) {
    ui_frame();
    ui_frame();
  }
  feed_input();
  canvas_.begin(view_.width, view_.height, render::Rgba::hex(0xffffff));
  if (fields_) {
    geo_ = draw_view(canvas_, *fields_, view_, particles_, status_line(), inset());
    plot_pane_ = panel_ && plot_ ? draw_plot_pane(canvas_.overlay(), *fields_, view_, plot_rect(),
                                                  std::clamp(std::round(view_.height / 45.0f), 12.0f, 20.0f))
                                 : PlotPane{};
  } else {
    canvas_.overlay().text(map_rect(view_.width, view_.height, inset()).centre(), 16,
                           "waiting for the first statistics", render::Rgba::hex(0x1a1a1a),
                           render::Align::centre, render::VAlign::middle);
  }
  if (panel_) panel();
  pointer_on_map();
  io::Image img = canvas_.finish();
  ++frames_;
  run_pending_action();
  return img;
}

render::Rect Viewer::plot_rect() const {
  const float column = panel_column(view_.width);
  const float h = std::round(std::min(0.42f * view_.height, 0.8f * column));
  return {0, static_cast<float>(view_.height) - h, column, h};
}

io::Image Viewer::view_image() {
  if (!fields_) throw Error("no fields to draw yet");
  return render_view(canvas_, *fields_, view_, particles_, status_line());
}

std::string Viewer::status_line() const {
  return "";
}

Probe probe_frame(const render::FieldSet& fs, const ViewState& v, const render::Rect& panel, double px,
                  double py) {
  Probe p = probe_view(fs, v, px, py, panel.w > 0 ? panel.right() : 0);
  if (panel.w > 0 && panel.h > 0 && px >= panel.x && px < panel.right() && py >= panel.y &&
      py < panel.bottom())
    p.over_map = false;
  return p;
}

nlohmann::json probe_json(const Probe& p) {
  // NaN (no data, no errors) becomes null, as nlohmann writes it.
  nlohmann::json j = {{"over_map", p.over_map}, {"field", p.field}, {"label", p.label},
                      {"units", p.units},       {"slice", p.slice}, {"slices", p.slices}};
  if (p.over_map) {
    j["value"] = p.value;
    j["error"] = p.error;
    j["x_mm"] = p.x * 1e3;
    j["z_mm"] = p.z * 1e3;
    j["x_origin"] = p.x_origin;
    j["z_origin"] = p.z_origin;
    j["pixel"] = {p.ix, p.iz};
    j["occupied"] = p.occupied;
  }
  return j;
}

Probe Viewer::probe(double px, double py) const {
  if (!fields_) throw Error("no fields to probe yet");
  return probe_frame(*fields_, view_, panel_ ? panel_rect_ : render::Rect{}, px, py);
}

nlohmann::json Viewer::state_json() const {
  using nlohmann::json;
  json j;
  j["view"] = {{"quantity", view_.quantity},
               {"intruders", view_.intruders},
               {"bin", view_.bin},
               {"slice", view_.slice},
               {"field", view_.field_name()},
               {"colormap", view_.colormap},
               {"auto_limits", view_.auto_limits},
               {"limit_lo", view_.limit_lo},
               {"limit_hi", view_.limit_hi},
               {"smooth", view_.smooth},
               {"show_field", view_.show_field},
               {"show_disks", view_.show_disks},
               {"show_arrows", view_.show_arrows},
               {"camera_x", view_.camera_x},
               {"camera_z", view_.camera_z},
               {"camera_width", view_.camera_width},
               {"width", view_.width},
               {"height", view_.height}};
  j["query"] = view_query(url_view());
  j["panel_on"] = panel_;
  j["plot_on"] = plot_;
  j["plot"] = {{"fields", plot_pane_.fields},
               {"bin", plot_pane_.bin},
               {"slice", plot_pane_.slice},
               {"points", plot_pane_.points},
               {"note", plot_pane_.note}};
  j["playing"] = playing_;
  j["frames_drawn"] = frames_;
  j["message"] = message_;
  j["source"] = source_;
  j["limits"] = {geo_.limits.lo, geo_.limits.hi};
  j["ticks_mm"] = {{"x", geo_.x_ticks_mm}, {"z", geo_.z_ticks_mm}};
  j["panel"] = {panel_rect_.x, panel_rect_.y, panel_rect_.w, panel_rect_.h};
  json w = json::object();
  for (const auto& [k, r] : widgets_) w[k] = {r.x, r.y, r.w, r.h};
  j["widgets"] = w;
  if (fields_) {
    const Available a = available(*fields_, view_);
    j["available"] = {
        {"quantities", a.quantities}, {"frames", a.frames}, {"bins", a.bins}, {"slices", a.slices}};
  }
  if (live_on_) j["live"] = {{"running", live_.running}, {"lines", live_.lines}};
  return j;
}

}  // namespace vb::viewer

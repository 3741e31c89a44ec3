#include "render/overlay.hpp"

#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "core/error.hpp"
#include "render/imgui_backend.hpp"

namespace vb::render {
namespace {

// Latin-1, combining marks (n̄), Greek, dashes and primes, super- and subscripts, arrows, and the maths signs
// the labels use.
const ImWchar kGlyphRanges[] = {0x0020, 0x00FF, 0x0300, 0x0308, 0x0391, 0x03C9, 0x2010, 0x2044, 0x2070,
                                0x209F, 0x2190, 0x2193, 0x2202, 0x2202, 0x2206, 0x2206, 0x2212, 0x2212,
                                0x221E, 0x221E, 0x2248, 0x2248, 0x2264, 0x2265, 0};
// Baked sizes (px); text of another size is drawn from the next larger one, scaled down.
constexpr float kSizes[] = {11, 13, 15, 18, 22, 27, 34};
constexpr const char* kFontPaths[] = {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
                                      "/usr/share/fonts/dejavu/DejaVuSans.ttf"};

// What ImGui's built-in font (ASCII and Latin-1 only) shows instead of the labels' other characters.
constexpr std::pair<const char*, const char*> kAsciiFallback[] = {
    {"\u2212", "-"}, {"\u0394", "D"},  {"\u03c9", "w"},  {"\u03c0", "pi"}, {"\u0304", ""},
    {"\u2080", "0"}, {"\u2081", "1"},  {"\u2082", "2"},  {"\u2013", "-"},  {"\u2014", "-"},
    {"\u2191", "^"}, {"\u2264", "<="}, {"\u2265", ">="}, {"\u2248", "~"}};

ImU32 col(Rgba c) {
  return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, c.a));
}
ImVec2 iv(Vec2f p) {
  return {p.x, p.y};
}

}  // namespace

struct Overlay::Impl {
  ImGuiContext* ctx = nullptr;
  std::vector<ImFont*> fonts;  // one per kSizes entry (all the same font when falling back)
  bool in_frame = false;
  bool ascii = false;    // the built-in font: transliterate what it lacks
  float line_scale = 1;  // every line width and dash length is multiplied by it (a print figure's)

  // The text as the font can show it; `buf` holds a transliteration when one is needed.
  std::string_view shown(std::string_view s, std::string& buf) const {
    if (!ascii) return s;
    buf.assign(s);
    for (const auto& [from, to] : kAsciiFallback)
      for (std::size_t p = buf.find(from); p != std::string::npos; p = buf.find(from, p + std::strlen(to)))
        buf.replace(p, std::strlen(from), to);
    return buf;
  }

  ImDrawList* dl() const {
    if (!in_frame) throw Error("overlay drawing outside begin()/end()");
    return ImGui::GetBackgroundDrawList();
  }
  ImFont* font_for(float size) const {
    for (std::size_t i = 0; i < fonts.size(); ++i)
      if (kSizes[i] >= size - 0.01f) return fonts[i];
    return fonts.back();
  }
};

Overlay::Overlay() : impl_(std::make_unique<Impl>()) {
  IMGUI_CHECKVERSION();
  impl_->ctx = ImGui::CreateContext();
  ImGui::SetCurrentContext(impl_->ctx);
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DeltaTime = 1.0f / 60;
  io.DisplaySize = ImVec2(64, 64);
  io.DisplayFramebufferScale = ImVec2(1, 1);
  // VIBROBED_FONT picks another TrueType file (and, when it is missing, shows what the fallback looks like).
  const char* chosen = std::getenv("VIBROBED_FONT");
  std::vector<std::string> candidates;
  if (chosen && *chosen)
    candidates.push_back(chosen);
  else
    candidates.assign(std::begin(kFontPaths), std::end(kFontPaths));
  std::string path;
  for (const auto& p : candidates)
    if (std::filesystem::is_regular_file(p)) {
      path = p;
      break;
    }
  if (!path.empty()) {
    ImFontConfig cfg;
    cfg.OversampleH = 2;
    cfg.OversampleV = 1;
    for (float s : kSizes) {
      ImFont* f = io.Fonts->AddFontFromFileTTF(path.c_str(), s, &cfg, kGlyphRanges);
      if (!f) break;
      impl_->fonts.push_back(f);
    }
  }
  if (impl_->fonts.size() != std::size(kSizes)) {
    std::fprintf(stderr,
                 "vibrobed: warning: font %s not found (apt-get install fonts-dejavu-core); using ImGui's "
                 "built-in font, which lacks Greek letters and subscripts\n",
                 candidates.front().c_str());
    io.Fonts->Clear();
    impl_->fonts.assign(std::size(kSizes), io.Fonts->AddFontDefault());
    impl_->ascii = true;
    font_source_ = "ImGui built-in (ProggyClean)";
  } else {
    font_source_ = path;
  }
  const bool built = io.Fonts->Build();
  if (!built || !imgui_backend_init()) {
    ImGui::DestroyContext(impl_->ctx);
    throw Error(built ? "ImGui's OpenGL3 backend failed to start (needs a current GL 3.3 core context)"
                      : "ImGui could not build its font atlas from " + font_source_);
  }
}

Overlay::~Overlay() {
  ImGui::SetCurrentContext(impl_->ctx);
  imgui_backend_shutdown();
  ImGui::DestroyContext(impl_->ctx);
}

void Overlay::begin(int width, int height) {
  ImGui::SetCurrentContext(impl_->ctx);
  ImGuiIO& io = ImGui::GetIO();
  io.DisplaySize = ImVec2(static_cast<float>(width), static_cast<float>(height));
  io.DeltaTime = 1.0f / 60;
  imgui_backend_new_frame();
  ImGui::NewFrame();
  impl_->in_frame = true;
  impl_->line_scale = 1;
}

void Overlay::end() {
  if (!impl_->in_frame) return;
  impl_->in_frame = false;
  ImGui::Render();
  imgui_backend_render(ImGui::GetDrawData());
}

void Overlay::set_line_scale(float s) {
  impl_->line_scale = s;
}

void Overlay::make_current() {
  ImGui::SetCurrentContext(impl_->ctx);
}

void Overlay::discard() {
  if (!impl_->in_frame) return;
  impl_->in_frame = false;
  ImGui::EndFrame();
}

Vec2f Overlay::text_size(float size, std::string_view text) const {
  std::string buf;
  const std::string_view s = impl_->shown(text, buf);
  const ImVec2 v = impl_->font_for(size)->CalcTextSizeA(size, 1e9f, 0, s.data(), s.data() + s.size());
  return {v.x, v.y};
}

void Overlay::text(Vec2f at, float size, std::string_view text, Rgba c, Align h, VAlign v) {
  std::string buf;
  const std::string_view s = impl_->shown(text, buf);
  const Vec2f sz = text_size(size, text);
  float x = at.x, y = at.y;
  if (h == Align::centre) x -= 0.5f * sz.x;
  if (h == Align::right) x -= sz.x;
  if (v == VAlign::middle) y -= 0.5f * sz.y;
  if (v == VAlign::bottom) y -= sz.y;
  // Whole pixels keep glyphs crisp (the atlas is sampled bilinearly).
  impl_->dl()->AddText(impl_->font_for(size), size, ImVec2(std::round(x), std::round(y)), col(c), s.data(),
                       s.data() + s.size());
}

void Overlay::text_vertical(Vec2f centre, float size, std::string_view text, Rgba c) {
  ImDrawList* dl = impl_->dl();
  std::string buf;
  const std::string_view s = impl_->shown(text, buf);
  const Vec2f sz = text_size(size, text);
  const int first = dl->VtxBuffer.Size;
  const ImVec2 origin(std::round(centre.x - 0.5f * sz.x), std::round(centre.y - 0.5f * sz.y));
  // ImGui culls glyphs against the clip rectangle before we rotate them: lay the text out unclipped, then
  // clip the rotated quads to the image as usual.
  dl->PushClipRect(ImVec2(-1e5f, -1e5f), ImVec2(1e5f, 1e5f), false);
  dl->AddText(impl_->font_for(size), size, origin, col(c), s.data(), s.data() + s.size());
  dl->PopClipRect();
  // Rotate the glyph quads just emitted by 90° counter-clockwise about the centre: (dx, dy) → (dy, −dx).
  for (int i = first; i < dl->VtxBuffer.Size; ++i) {
    ImVec2& p = dl->VtxBuffer[i].pos;
    const float dx = p.x - centre.x, dy = p.y - centre.y;
    p = ImVec2(centre.x + dy, centre.y - dx);
  }
}

void Overlay::line(Vec2f a, Vec2f b, Rgba c, float width) {
  impl_->dl()->AddLine(iv(a), iv(b), col(c), width * impl_->line_scale);
}

void Overlay::polyline(std::span<const Vec2f> pts, Rgba c, float width, bool closed) {
  if (pts.size() < 2) return;
  std::vector<ImVec2> p(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) p[i] = iv(pts[i]);
  impl_->dl()->AddPolyline(p.data(), static_cast<int>(p.size()), col(c), closed ? ImDrawFlags_Closed : 0,
                           width * impl_->line_scale);
}

void Overlay::dashed_polyline(std::span<const Vec2f> pts, Rgba c, float width, float dash, float gap) {
  if (pts.size() < 2 || dash <= 0) return polyline(pts, c, width);
  dash *= impl_->line_scale;  // polyline scales the width
  gap *= impl_->line_scale;
  const float period = dash + gap;
  float phase = 0;  // distance along the current period
  std::vector<Vec2f> piece;
  for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
    const Vec2f a = pts[i], b = pts[i + 1];
    const float len = std::hypot(b.x - a.x, b.y - a.y);
    float s = 0;
    while (s < len) {
      const bool on = phase < dash;
      const float step = std::min(len - s, (on ? dash : period) - phase);
      const Vec2f p0{a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len};
      const Vec2f p1{a.x + (b.x - a.x) * (s + step) / len, a.y + (b.y - a.y) * (s + step) / len};
      if (on) {
        if (piece.empty()) piece.push_back(p0);
        piece.push_back(p1);
      }
      s += step;
      phase += step;
      if (phase >= period - 1e-4f) phase = 0;
      if (on && phase >= dash - 1e-4f) {
        polyline(piece, c, width);
        piece.clear();
      }
    }
  }
  polyline(piece, c, width);
}

void Overlay::rect(const Rect& r, Rgba c, float width) {
  impl_->dl()->AddRect(ImVec2(r.x, r.y), ImVec2(r.right(), r.bottom()), col(c), 0, 0,
                       width * impl_->line_scale);
}
void Overlay::rect_filled(const Rect& r, Rgba c) {
  impl_->dl()->AddRectFilled(ImVec2(r.x, r.y), ImVec2(r.right(), r.bottom()), col(c));
}
void Overlay::circle(Vec2f c, float r, Rgba k, float width) {
  impl_->dl()->AddCircle(iv(c), r, col(k), 0, width * impl_->line_scale);
}
void Overlay::circle_filled(Vec2f c, float r, Rgba k) {
  impl_->dl()->AddCircleFilled(iv(c), r, col(k), 0);
}
void Overlay::triangle_filled(Vec2f a, Vec2f b, Vec2f c, Rgba k) {
  impl_->dl()->AddTriangleFilled(iv(a), iv(b), iv(c), col(k));
}

void Overlay::convex_filled_sharp(std::span<const Vec2f> pts, Rgba c) {
  ImDrawList* dl = impl_->dl();
  std::vector<ImVec2> p(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) p[i] = iv(pts[i]);
  const ImDrawListFlags saved = dl->Flags;
  dl->Flags &= ~ImDrawListFlags_AntiAliasedFill;
  dl->AddConvexPolyFilled(p.data(), static_cast<int>(p.size()), col(c));
  dl->Flags = saved;
}

void Overlay::push_clip(const Rect& r) {
  impl_->dl()->PushClipRect(ImVec2(r.x, r.y), ImVec2(r.right(), r.bottom()), true);
}
void Overlay::pop_clip() {
  impl_->dl()->PopClipRect();
}

std::vector<double> nice_ticks(double lo, double hi, int target, int* decimals) {
  std::vector<double> t;
  if (!(hi > lo) || target < 1) return t;
  const double raw = (hi - lo) / target;
  const double e = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * e;
  for (double m : {1.0, 2.0, 2.5, 5.0})
    if (m * e >= raw) {
      step = m * e;
      break;
    }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double v = first; v <= hi + step * 1e-9; v += step) t.push_back(std::fabs(v) < step * 1e-9 ? 0.0 : v);
  if (decimals) {
    int d = 0;
    double s = step;
    while (d < 8 && std::fabs(s - std::round(s)) > 1e-9 * std::max(1.0, std::fabs(s))) {
      s *= 10;
      ++d;
    }
    *decimals = d;
  }
  return t;
}

}  // namespace vb::render

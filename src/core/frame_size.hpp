#pragma once
// The one reader of a frame size "WxH" (movies, the viewer, figures' sizes): digits, 'x' or 'X', digits and
// nothing else, each side 1–99999 px, so "4096x4096junk", "99999999999x2" or "-5x3" never read as a size.
// Callers then apply their own bounds (render::check_movie_size, the viewer's).
#include <optional>
#include <string_view>
#include <utility>

namespace vb {

inline std::optional<std::pair<int, int>> parse_frame_size(std::string_view s) {
  auto side = [](std::string_view t) -> std::optional<int> {
    if (t.empty() || t.size() > 5) return std::nullopt;
    int v = 0;
    for (char c : t) {
      if (c < '0' || c > '9') return std::nullopt;
      v = v * 10 + (c - '0');
    }
    return v > 0 ? std::optional<int>(v) : std::nullopt;
  };
  const auto x = s.find_first_of("xX");
  if (x == std::string_view::npos) return std::nullopt;
  const auto w = side(s.substr(0, x)), h = side(s.substr(x + 1));
  if (!w || !h) return std::nullopt;
  return std::pair{*w, *h};
}

}  // namespace vb

// `vibrobed compare A.png B.png`: are two images the same within a tolerance?
#include "render/compare.hpp"

#include <cstdio>

#include "app/render_commands.hpp"
#include "core/error.hpp"
#include "core/format.hpp"
#include "io/atomic_file.hpp"
#include "io/png.hpp"

namespace vb::app {

int compare_command(const CompareOptions& o) {
  if (!(o.rms >= 0 && o.rms <= 255))
    throw Error("--rms " + format_number(o.rms, 6) + " is out of range: allowed 0 … 255");
  if (o.max < 0 || o.max > 255)
    throw Error("--max " + std::to_string(o.max) + " is out of range: allowed 0 … 255");
  if (!o.diff.empty()) check_png_name(o.diff, "--diff");
  if (!o.diff.empty())
    for (const std::string& in : {o.a, o.b})
      if (io::same_file(o.diff, in))
        throw Error("--diff " + o.diff + " is the input " + in +
                    ": writing the diff would overwrite it; give "
                    "another file name");
  if (o.max_pixels < 1 || o.max_pixels > io::kMaxPngPixels)
    throw Error("--max-pixels " + std::to_string(o.max_pixels) + " is out of range: 1 … " +
                std::to_string(io::kMaxPngPixels) + " (64 Mpixel)");
  // A small file may inflate to the whole limit (a PNG of 190 KB holds 64 Mpixel): the default is lower
  // than what the PNG reader allows, and the refusal names the flag that raises it.
  const std::string raise = "raise the limit with --max-pixels (default 16777216 = 16 Mpixel, at most " +
                            std::to_string(io::kMaxPngPixels) + ")";
  const io::Image a = io::read_png(o.a, o.max_pixels, raise), b = io::read_png(o.b, o.max_pixels, raise);
  io::Image diff;
  const render::CompareResult r = render::compare_images(a, b, o.diff.empty() ? nullptr : &diff);
  if (!r.same_size) {
    std::printf("%s is %d×%d but %s is %d×%d: different sizes\n", o.a.c_str(), r.width_a, r.height_a,
                o.b.c_str(), r.width_b, r.height_b);
    return 1;
  }
  const bool ok = render::within(r, {o.rms, o.max});
  std::printf(
      "%d×%d: RMS %.4f, max channel difference %d, %lld of %lld pixels differ (%.3f %%): %s "
      "(tolerance RMS ≤ %g, max ≤ %d)\n",
      r.width_a, r.height_a, r.rms, r.max_diff, static_cast<long long>(r.differing),
      static_cast<long long>(r.pixels), 100.0 * r.differing / r.pixels, ok ? "within tolerance" : "DIFFERENT",
      o.rms, o.max);
  if (!o.diff.empty()) {
    io::write_png(o.diff, diff);
    std::printf("diff image: %s\n", o.diff.c_str());
  }
  return ok ? 0 : 1;
}

}  // namespace vb::app

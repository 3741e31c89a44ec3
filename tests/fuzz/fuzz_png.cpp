// Fuzz target: the PNG reader. Any bytes decode to an image within the size limits (io/png.hpp) or give one
// vb::Error; the decoded pixels match the stated size.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "core/error.hpp"
#include "io/png.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<unsigned char> bytes(data, data + size);
  try {
    const vb::io::Image img = vb::io::decode_png(bytes, "fuzz.png");
    const std::uint64_t px = std::uint64_t(img.width) * std::uint64_t(img.height);
    if (img.width <= 0 || img.height <= 0 || px > vb::io::kMaxPngPixels ||
        img.pixels.size() != px * static_cast<std::uint64_t>(img.channels))
      std::abort();
  } catch (const vb::Error&) {
  }
  return 0;
}

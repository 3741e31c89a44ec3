#pragma once
// What a viewer shows: the field (quantity, intruder frame, separation bin), the phase slice, the colour
// scale, the layers and the camera, at a given image size. view.toml is this struct written out: "Save view"
// in the browser writes it and `vibrobed render DIR --view view.toml` replays it to the same pixels.
#include <string>
#include <vector>

namespace vb::render {
class FieldSet;
}

namespace vb::viewer {

struct ViewState {
  // The field: quantity n, k, p, dn or dk (n̄, K̄, P, Δn, ΔK) in the frame of 0, 1 or 2 intruders; two-intruder
  // fields are per separation bin. Names as the analysis writes them: n0, dk1, dn2_b3.
  std::string quantity = "dn";
  int intruders = 1;
  int bin = 3;
  int slice = 0;  // phase slice k (ωt = 2πk/slices)

  std::string colormap = "auto";  // auto (coolwarm for Δ fields, viridis otherwise), viridis, coolwarm, gray
  bool auto_limits = true;        // from every slice of the field: automatic_limits (view_frame)
  double limit_lo = -1, limit_hi = 1;
  bool smooth = false;  // bilinear between pixel centres instead of the paper's pixels

  bool show_field = true, show_disks = true, show_arrows = true;

  // Camera: the centre of the view and the width it shows (m); width ≤ 0 fits the field.
  double camera_x = 0, camera_z = 0, camera_width = 0;

  int width = 1280, height = 800;  // px of the image

  std::string field_name() const;
  bool operator==(const ViewState&) const = default;
};

// The fields `fs` can show, as names (n0, dn1, dk2_b3, …), and the quantities / frames / bins among them.
struct Available {
  std::vector<std::string> quantities;  // of the chosen frame, in the order n, k, p, dn, dk
  std::vector<int> frames;              // intruder counts 0, 1, 2 that have any map
  std::vector<int> bins;                // of two-intruder maps
  int slices = 0;                       // of the chosen field (0: none)
};
Available available(const render::FieldSet& fs, const ViewState& v);

// Moves `v` onto a field that exists (keeping what it can: the frame, then the quantity, then the bin) and
// clamps the slice. Returns false when `fs` has no maps at all.
bool settle_on_field(const render::FieldSet& fs, ViewState& v);

// TOML text of a view (every key written) and back. read_view throws vb::Error naming the file, the key and
// what is allowed for unknown keys, wrong types and impossible values.
std::string view_to_toml(const ViewState& v);
ViewState view_from_toml(const std::string& text, const std::string& source);
ViewState read_view(const std::string& path);

// Frames stream at most this large; views and exports are refused beyond it.
constexpr int kMaxViewSide = 4096;

}  // namespace vb::viewer

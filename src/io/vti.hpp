#pragma once
// Maps as VTK ImageData (.vti) for ParaView: one file per phase slice of a map [slice, z, x] (x → VTK x, the
// height z → VTK y, one point per pixel centre, spacing = the pixel size in m, origin = the first pixel
// centre), the value and its standard error as two Float64 point arrays, base64 inline binary (NaN kept,
// well-formed XML); a .pvd per map lists its slices with the phase ωt/2π = k/slices as the time.
#include <string>
#include <vector>

#include "core/field.hpp"

namespace vb::io {

// Whether the field is a map this writer takes: axes slice, z, x with at least one pixel each.
bool is_vti_map(const Field& f);
// Slice k of map f as a .vti document. Throws vb::Error for a field that is not a map or whose pixels are
// not evenly spaced.
std::string vti_text(const Field& f, std::size_t k);
// Writes DIR/<name>_<kkk>.vti for every slice and DIR/<name>.pvd (atomically); returns the files written.
std::vector<std::string> write_vti_map(const std::string& dir, const Field& f);

}  // namespace vb::io

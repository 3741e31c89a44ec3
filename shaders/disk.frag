#version 330 core
// The signed distance to the disk's edge in pixels gives a one-pixel anti-aliased rim and an outline band.
// No discard: fragments outside have zero coverage, and blending them was cheaper on llvmpipe than killing
// them.
in vec2 v_unit;
flat in float v_rmin_px;
flat in vec4 v_colour;

uniform vec4 u_edge_colour;  // outline colour; alpha is its strength
uniform float u_edge_px;     // outline width (px), 0 for none

out vec4 o_colour;

void main() {
  float d = (length(v_unit) - 1.0) * v_rmin_px;  // px, < 0 inside
  float cover = clamp(0.5 - d, 0.0, 1.0);
  float edge = clamp(d + u_edge_px + 0.5, 0.0, 1.0) * u_edge_colour.a * step(0.0, u_edge_px - 0.001);
  o_colour = vec4(mix(v_colour.rgb, u_edge_colour.rgb, edge), mix(v_colour.a, 1.0, edge) * cover);
}

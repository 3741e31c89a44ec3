#version 330 core
// The signed distance to the disk's edge in pixels gives a one-pixel anti-aliased rim and an outline band.
// No discard: fragments outside have zero coverage, and blending them was cheaper on llvmpipe than killing
// them. A rotation mark is a radial line from the centre to the rim along v_mark, dark on light fills and light
// on dark ones; disks without one take the unmarked path, unchanged, so their pixels keep every bit.
in vec2 v_unit;
flat in float v_rmin_px;
flat in vec4 v_colour;
flat in vec2 v_mark;

uniform vec4 u_edge_colour;  // outline colour; alpha is its strength
uniform float u_edge_px;     // outline width (px), 0 for none

out vec4 o_colour;

// The mark's coverage: within half a line width of the ray from the centre along v_mark (px), anti-aliased;
// the line is 12 % of the radius wide and at least 1.2 px, and disks under 2 px get none (it would fill them).
float mark_cover() {
  float along = dot(v_unit, v_mark) * v_rmin_px;
  float across = abs(v_unit.x * v_mark.y - v_unit.y * v_mark.x) * v_rmin_px;
  float half_width = max(0.6, 0.06 * v_rmin_px);
  return clamp(half_width + 0.5 - across, 0.0, 1.0) * clamp(along + 0.5, 0.0, 1.0) * step(2.0, v_rmin_px);
}

void main() {
  float d = (length(v_unit) - 1.0) * v_rmin_px;  // px, < 0 inside
  float cover = clamp(0.5 - d, 0.0, 1.0);
  float edge = clamp(d + u_edge_px + 0.5, 0.0, 1.0) * u_edge_colour.a * step(0.0, u_edge_px - 0.001);
  o_colour = vec4(mix(v_colour.rgb, u_edge_colour.rgb, edge), mix(v_colour.a, 1.0, edge) * cover);
  if (dot(v_mark, v_mark) > 0.5) {
    float m = 0.9 * mark_cover() * (1.0 - edge);
    vec3 ink = dot(v_colour.rgb, vec3(0.299, 0.587, 0.114)) > 0.5 ? vec3(0.08) : vec3(0.95);
    o_colour = vec4(mix(o_colour.rgb, ink, m), mix(o_colour.a, cover, m));
  }
}

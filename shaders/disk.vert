#version 330 core
// One instanced quad per disk, expanded from gl_VertexID (triangle strip of 4 corners) around the centre.
layout(location = 0) in vec3 a_disk;    // centre x, z and radius (m)
layout(location = 1) in vec4 a_colour;  // fill colour, straight alpha
layout(location = 2) in vec2 a_mark;    // the rotation mark's direction (cos θ, sin θ); (0, 0): none

uniform vec4 u_world_to_ndc;  // ndc = world * xy + zw
uniform vec2 u_px_per_m;      // pixels per metre along x and z
uniform vec2 u_ndc_per_px;    // 2 / framebuffer size
uniform float u_pad_px;       // quad margin beyond the radius, room for the anti-aliased edge

out vec2 v_unit;           // fragment position relative to the centre, in radii (ellipse → unit circle)
flat out float v_rmin_px;  // the smaller radius in px: converts unit distances to pixels at the edge
flat out vec4 v_colour;
flat out vec2 v_mark;

void main() {
  vec2 corner = vec2((gl_VertexID & 1) != 0 ? 1.0 : -1.0, (gl_VertexID & 2) != 0 ? 1.0 : -1.0);
  vec2 radius_px = a_disk.z * u_px_per_m;
  vec2 offset_px = corner * (radius_px + vec2(u_pad_px));
  v_unit = offset_px / radius_px;
  v_rmin_px = min(radius_px.x, radius_px.y);
  v_colour = a_colour;
  v_mark = a_mark;
  vec2 centre = a_disk.xy * u_world_to_ndc.xy + u_world_to_ndc.zw;
  gl_Position = vec4(centre + offset_px * u_ndc_per_px, 0.0, 1.0);
}

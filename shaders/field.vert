#version 330 core
// A rectangle in world coordinates (triangle strip from gl_VertexID); the fragment shader samples the grid at
// the texture coordinate interpolated here (linear in world coordinates, so exact).
uniform vec4 u_rect;          // x0, z0, x1, z1 (m): the area to cover
uniform vec4 u_grid_edges;    // x0, z0, x1, z1 (m): outer edges of the grid's first and last pixels
uniform vec4 u_world_to_ndc;  // ndc = world * xy + zw

out vec2 v_uv;

void main() {
  vec2 t = vec2((gl_VertexID & 1) != 0 ? 1.0 : 0.0, (gl_VertexID & 2) != 0 ? 1.0 : 0.0);
  vec2 world = mix(u_rect.xy, u_rect.zw, t);
  v_uv = (world - u_grid_edges.xy) / (u_grid_edges.zw - u_grid_edges.xy);
  gl_Position = vec4(world * u_world_to_ndc.xy + u_world_to_ndc.zw, 0.0, 1.0);
}

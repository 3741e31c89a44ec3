#version 330 core
// A scalar grid (R32F texture, nearest or linear filtering) through a colormap (256-entry texture).
in vec2 v_uv;

uniform sampler2D u_grid;
uniform sampler2D u_colormap;
uniform vec2 u_limits;       // values mapped to the colormap's ends
uniform vec4 u_nan_colour;   // shown where the grid holds NaN (no data)
uniform float u_alpha;
uniform float u_fade_below;  // fraction of the range over which low values fade in (0: off)
uniform vec4 u_over;         // rgb: composite over this colour here (a = 1), instead of blending (a = 0)

out vec4 o_colour;

void main() {
  float v = texture(u_grid, v_uv).r;
  vec4 c;
  if (isnan(v) || isinf(v)) {
    c = vec4(u_nan_colour.rgb, u_nan_colour.a * u_alpha);
  } else {
    float t = clamp((v - u_limits.x) / (u_limits.y - u_limits.x), 0.0, 1.0);
    // Texel i holds t = i / 255: sample between texel centres so the interpolation matches Colormap::at.
    vec3 rgb = texture(u_colormap, vec2((t * 255.0 + 0.5) / 256.0, 0.5)).rgb;
    float fade = u_fade_below > 0.0 ? clamp(t / u_fade_below, 0.0, 1.0) : 1.0;
    c = vec4(rgb, u_alpha * fade);
  }
  o_colour = u_over.a > 0.0 ? vec4(mix(u_over.rgb, c.rgb, c.a), 1.0) : c;
}

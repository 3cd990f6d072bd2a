#pragma once
// Private to ridgeline::render: the GLSL 3.30 core programs of the replay renderer.

namespace ridgeline::render::detail::shaders {

// Terrain: positions from the LOD mesh, colour (layer + hillshade) from a full-resolution texture.
inline constexpr const char* kTerrainVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_mvp;
uniform vec2 u_uv_origin;
uniform vec2 u_uv_scale;
out vec2 v_uv;
void main() {
  v_uv = (a_position.xy - u_uv_origin) * u_uv_scale;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";
// Alpha: what the edge smoothing may change (see begin_frame in ReplayRenderer.cpp).
inline constexpr const char* kTerrainFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_texture;
uniform float u_edge_alpha;
out vec4 o_color;
void main() { o_color = vec4(texture(u_texture, v_uv).rgb, u_edge_alpha); })";

// Depth only (the terrain's multisampled depth, see draw_terrain).
inline constexpr const char* kDepthVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_mvp;
void main() { gl_Position = u_mvp * vec4(a_position, 1.0); })";
inline constexpr const char* kDepthFragment = R"(#version 330 core
void main() {})";

// Lit solids (vehicle, obstacles): one colour per draw, Lambert light plus ambient.
inline constexpr const char* kLitVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
uniform mat4 u_mvp;
uniform mat3 u_normal_matrix;
out vec3 v_normal;
void main() {
  v_normal = u_normal_matrix * a_normal;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";
inline constexpr const char* kLitFragment = R"(#version 330 core
in vec3 v_normal;
uniform vec4 u_color;
uniform vec3 u_light;
out vec4 o_color;
void main() {
  vec3 n = normalize(v_normal);
  float light = 0.42 + 0.58 * max(dot(n, u_light), 0.0) + 0.12 * max(n.z, 0.0);
  o_color = vec4(min(u_color.rgb * light, vec3(1.0)), u_color.a);
})";

// Thick lines: each segment becomes a screen-space quad; the fragment shader keeps the pixels
// within u_radius_px of the segment (round caps and joins) with an anti-aliased edge.
inline constexpr const char* kLineVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
uniform mat4 u_mvp;
out vec4 v_color;
void main() {
  v_color = a_color;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";
inline constexpr const char* kLineGeometry = R"(#version 330 core
layout(lines) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
uniform float u_radius_px;
uniform float u_depth_bias;
in vec4 v_color[];
out vec4 g_color;
flat out vec2 g_p0;
flat out vec2 g_p1;
void main() {
  vec4 c0 = gl_in[0].gl_Position;
  vec4 c1 = gl_in[1].gl_Position;
  if (c0.w <= 1e-5 || c1.w <= 1e-5) return;
  vec2 s0 = (c0.xy / c0.w * 0.5 + 0.5) * u_viewport;
  vec2 s1 = (c1.xy / c1.w * 0.5 + 0.5) * u_viewport;
  vec2 d = s1 - s0;
  float len = length(d);
  vec2 dir = len > 1e-4 ? d / len : vec2(1.0, 0.0);
  vec2 nrm = vec2(-dir.y, dir.x);
  float r = u_radius_px + 1.0;
  float z0 = c0.z / c0.w - u_depth_bias;
  float z1 = c1.z / c1.w - u_depth_bias;
  vec2 corner[4] = vec2[4](s0 - dir * r - nrm * r, s0 - dir * r + nrm * r, s1 + dir * r - nrm * r, s1 + dir * r + nrm * r);
  for (int i = 0; i < 4; ++i) {
    bool first = i < 2;
    gl_Position = vec4(corner[i] / u_viewport * 2.0 - 1.0, first ? z0 : z1, 1.0);
    g_color = first ? v_color[0] : v_color[1];
    g_p0 = s0;
    g_p1 = s1;
    EmitVertex();
  }
  EndPrimitive();
})";
inline constexpr const char* kLineFragment = R"(#version 330 core
in vec4 g_color;
flat in vec2 g_p0;
flat in vec2 g_p1;
uniform float u_radius_px;
uniform vec4 u_override;
uniform int u_use_override;
out vec4 o_color;
void main() {
  vec2 p = gl_FragCoord.xy;
  vec2 d = g_p1 - g_p0;
  float t = clamp(dot(p - g_p0, d) / max(dot(d, d), 1e-6), 0.0, 1.0);
  float dist = length(p - (g_p0 + t * d));
  float coverage = clamp(u_radius_px - dist + 0.5, 0.0, 1.0);
  if (coverage <= 0.0) discard;
  vec4 c = u_use_override != 0 ? vec4(u_override.rgb, u_override.a * g_color.a) : g_color;
  o_color = vec4(c.rgb, c.a * coverage);
})";

// Markers: points become screen-space discs. Style 0: filled disc with a dark rim; 1: a ring;
// 2: a cross.
inline constexpr const char* kMarkerVertex = R"(#version 330 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec4 a_color;
layout(location = 2) in vec2 a_size_style;
uniform mat4 u_mvp;
out vec4 v_color;
out vec2 v_size_style;
void main() {
  v_color = a_color;
  v_size_style = a_size_style;
  gl_Position = u_mvp * vec4(a_position, 1.0);
})";
inline constexpr const char* kMarkerGeometry = R"(#version 330 core
layout(points) in;
layout(triangle_strip, max_vertices = 4) out;
uniform vec2 u_viewport;
uniform float u_depth_bias;
in vec4 v_color[];
in vec2 v_size_style[];
out vec4 g_color;
flat out vec2 g_centre;
flat out float g_radius;
flat out float g_style;
void main() {
  vec4 c = gl_in[0].gl_Position;
  if (c.w <= 1e-5) return;
  vec2 s = (c.xy / c.w * 0.5 + 0.5) * u_viewport;
  float r = v_size_style[0].x + 1.0;
  float z = c.z / c.w - u_depth_bias;
  for (int i = 0; i < 4; ++i) {
    vec2 corner = s + r * vec2((i & 1) == 0 ? -1.0 : 1.0, (i & 2) == 0 ? -1.0 : 1.0);
    gl_Position = vec4(corner / u_viewport * 2.0 - 1.0, z, 1.0);
    g_color = v_color[0];
    g_centre = s;
    g_radius = v_size_style[0].x;
    g_style = v_size_style[0].y;
    EmitVertex();
  }
  EndPrimitive();
})";
inline constexpr const char* kMarkerFragment = R"(#version 330 core
in vec4 g_color;
flat in vec2 g_centre;
flat in float g_radius;
flat in float g_style;
out vec4 o_color;
void main() {
  vec2 q = gl_FragCoord.xy - g_centre;
  float dist = length(q);
  float rim = max(1.5, 0.22 * g_radius);
  vec3 dark = vec3(0.08, 0.08, 0.08);
  float outside = clamp(dist - g_radius + 0.5, 0.0, 1.0);
  if (outside >= 1.0) discard;
  vec3 rgb;
  float alpha = 1.0 - outside;
  if (g_style < 0.5) {
    rgb = mix(g_color.rgb, dark, clamp(dist - (g_radius - rim) + 0.5, 0.0, 1.0));
  } else if (g_style < 1.5) {
    float band = abs(dist - (g_radius - 1.5 * rim));
    float inner = clamp(band - 0.5 * rim + 0.5, 0.0, 1.0);
    rgb = mix(g_color.rgb, dark, inner);
    alpha *= clamp((g_radius - 3.0 * rim) - dist + 0.5, 0.0, 1.0) > 0.99 ? 0.0 : 1.0;
  } else {
    float arm = min(abs(q.x - q.y), abs(q.x + q.y)) * 0.70710678;
    float fill = clamp(rim - arm + 0.5, 0.0, 1.0);
    float edge = clamp(2.0 * rim - arm + 0.5, 0.0, 1.0);
    if (edge <= 0.0) discard;
    rgb = mix(dark, g_color.rgb, fill);
    alpha *= edge;
  }
  o_color = vec4(rgb, alpha * g_color.a);
})";

}  // namespace ridgeline::render::detail::shaders

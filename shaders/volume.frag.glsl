// Direct volume rendering (paper 5.2): front-to-back ray marching in voxel space with
// empty-space skipping over a coarse brick grid, early ray termination, per-object opacity
// tables, lighting, silhouettes and cutaways.
in vec2 v_ndc;
out vec4 frag_colour;

uniform mat4 u_inv_view_proj;  // clip -> world
uniform float u_step;          // voxels
uniform vec4 u_background;
uniform usampler3D u_skip;     // per brick: 0 active, d = Chebyshev distance to an active brick
uniform ivec3 u_brick_dims;
uniform float u_brick;         // voxels per brick edge
uniform float u_inv_brick;
uniform int u_skipping;
uniform float u_termination;   // stop once accumulated opacity exceeds this
uniform float u_min_value;     // below this normalised value no shown object has any opacity
uniform vec4 u_clip[4];        // voxel space: kept where dot(xyz, p) + w <= 0
uniform int u_clip_count;
uniform vec3 u_ellipsoid_scale;   // voxel p -> unit sphere space: p * scale - offset
uniform vec3 u_ellipsoid_offset;
uniform float u_ellipsoid_falloff;
uniform int u_ellipsoid;
uniform float u_max_step;      // adaptive step: the longest step through samples below u_min_value

// Compile-time switches (renderer flags turn them off for comparisons; bench/render times each).
#ifndef LIMNER_JITTER
#define LIMNER_JITTER 1         // per-pixel ray start offset: banding becomes fine noise
#endif
#ifndef LIMNER_ADAPTIVE_STEP
#define LIMNER_ADAPTIVE_STEP 1  // longer steps through samples that cannot contribute
#endif
#ifndef LIMNER_CUBE_CACHE
#define LIMNER_CUBE_CACHE 1     // the tiling lookup only when the tiling cell or the object changes
#endif
#ifndef LIMNER_REFINE_ENTRY
#define LIMNER_REFINE_ENTRY LIMNER_JITTER  // the first surface found again at a quarter step (below)
#endif

// The ray in voxel space, clipped to the volume box and to each clip plane's kept half-space.
struct Ray {
  vec3 origin, direction, inv_direction;
  vec3 to_viewer;    // world space, towards the eye
  float t_enter;     // where the ray enters the box and the kept half-spaces
  float t_exit;
};

Ray setup_ray() {
  vec4 near_h = u_inv_view_proj * vec4(v_ndc, -1.0, 1.0);
  vec4 far_h = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 near_w = near_h.xyz / near_h.w;
  vec3 ray_w = normalize(far_h.xyz / far_h.w - near_w);
  Ray r;
  r.origin = near_w / u_spacing;
  r.direction = normalize(ray_w / u_spacing);
  vec3 safe_rd = mix(r.direction, vec3(1e-7), lessThan(abs(r.direction), vec3(1e-7)));
  r.inv_direction = 1.0 / safe_rd;
  r.to_viewer = -ray_w;
  vec3 t0 = (vec3(0.0) - r.origin) * r.inv_direction;
  vec3 t1 = (u_dims - r.origin) * r.inv_direction;
  vec3 tmin = min(t0, t1);
  vec3 tmax = max(t0, t1);
  r.t_enter = max(max(max(tmin.x, tmin.y), tmin.z), 0.0);
  r.t_exit = min(min(tmax.x, tmax.y), tmax.z);
  for (int i = 0; i < 4; ++i) {
    if (i >= u_clip_count) break;
    float denom = dot(u_clip[i].xyz, r.direction);
    float num = dot(u_clip[i].xyz, r.origin) + u_clip[i].w;
    if (abs(denom) < 1e-9) {
      if (num > 0.0) r.t_exit = -1.0;
    } else {
      float t = -num / denom;
      if (denom > 0.0) r.t_exit = min(r.t_exit, t);
      else r.t_enter = max(r.t_enter, t);
    }
  }
  return r;
}

// Where this pixel's regular sample grid starts.
float first_sample(Ray r) {
#if LIMNER_JITTER
  // Interleaved gradient noise: a fixed offset in [0, 1) step per pixel, so a still view renders
  // the same every time and every ray keeps its own regular sample grid.
  return r.t_enter + u_step * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
#else
  return r.t_enter;
#endif
}

// Empty-space skipping: true when p lies in an empty brick, with t moved past the empty bricks
// around it (on this ray's sample grid, so skipping never changes which samples are taken).
bool skip_empty(Ray r, vec3 p, float t_grid, inout float t, inout float dt, inout ivec3 active_brick) {
  ivec3 b = clamp(ivec3(p * u_inv_brick), ivec3(0), u_brick_dims - 1);
  if (u_skipping == 0 || b == active_brick) return false;
  int d = int(texelFetch(u_skip, b, 0).r);
  if (d == 0) {
    active_brick = b;
    return false;
  }
  vec3 lo = vec3(b - ivec3(d - 1)) * u_brick;
  vec3 hi = vec3(b + ivec3(d)) * u_brick;
  vec3 exits = (mix(lo, hi, step(0.0, r.direction)) - r.origin) * r.inv_direction;
  float t_out = min(min(exits.x, exits.y), exits.z);
  t = max(t + u_step, t_grid + ceil((t_out - t_grid) / u_step) * u_step);
  dt = u_step;
  return true;
}

// Adaptive step: true when a long step landed on a sample that may contribute, with t moved back
// to the first fine-grid sample after the last empty one (every such sample is taken at u_step).
bool adapt_step(float value, inout float t, inout float dt) {
#if LIMNER_ADAPTIVE_STEP
  if (value >= u_min_value && dt > u_step) {
    t -= dt - u_step;
    dt = u_step;
    return true;
  }
  dt = value < u_min_value ? min(dt * 2.0, u_max_step) : u_step;
#endif
  return false;
}

// Entry refinement: at the ray's first sample that shows anything, true with t moved back to
// march the step before it again at a quarter step (from the entry face itself when that lies
// within it), so the depth where a surface is first seen no longer follows the per-pixel jitter,
// which drew a fine crosshatch on surfaces seen close up, at grazing angles and on cut faces.
// `state`: 0 not yet, 1 refining, 2 done.
bool refine_entry(float t_enter, inout float t, inout float dt, inout int state) {
#if LIMNER_REFINE_ENTRY
  if (state == 0) {
    state = 1;
    float t_lo = t - u_step;
    t = t_lo <= t_enter ? t_enter : t_lo + 0.25 * u_step;
    return true;
  }
  if (state == 1) {
    state = 2;
    dt = u_step;
  }
#endif
  return false;
}

// The object's texture colour at p: the tiling lookup only when the cell changes.
vec3 texture_colour(vec3 p, ObjectGpu ob, inout ivec3 cube_cell, inout int cube) {
#if LIMNER_CUBE_CACHE
  vec3 q = tiling_point(p, ob);
  ivec3 cell = tiling_cell(q);
  if (cell != cube_cell) {
    cube_cell = cell;
    cube = cube_at(cell);
  }
  return cube_texel(q, cell, cube, ob);
#else
  return cube_colour(p, ob);
#endif
}

// Lighting and silhouette of a sample: its colour, and its opacity raised where it is an edge.
vec3 shade(ObjectGpu ob, vec3 colour, vec4 g, vec3 to_viewer, inout float alpha) {
  vec3 n = g.rgb * 2.0 - 1.0;
  float w = gradient_weight(g.a);
  float lit = ob.shading.x + ob.shading.y * mix(1.0, abs(dot(n, u_light)), w);
  colour *= lit;
  float edge = 1.0 - abs(dot(n, to_viewer));
  float s = ob.silhouette.w * w * edge * edge;
  alpha = mix(alpha, min(1.0, alpha * 4.0), s);
  return mix(colour, ob.silhouette.rgb, s);
}

// Front-to-back compositing; true once the ray is opaque enough to stop.
bool composite(inout vec4 acc, vec3 colour, float alpha) {
  alpha = 1.0 - pow(max(1.0 - alpha, 0.0), u_step);  // opacity per voxel -> per step
  acc.rgb += (1.0 - acc.a) * alpha * clamp(colour, 0.0, 1.0);
  acc.a += (1.0 - acc.a) * alpha;
  if (acc.a <= u_termination) return false;
  // What lies behind is almost always more of the same material: fill the remaining
  // transparency with this sample's colour rather than dropping it.
  acc.rgb += (1.0 - acc.a) * clamp(colour, 0.0, 1.0);
  acc.a = 1.0;
  return true;
}

void main() {
  Ray r = setup_ray();
  float t_grid = first_sample(r);
  vec4 acc = vec4(0.0);
  float t = t_grid;
  float dt = u_step;  // u_step, or (adaptive) a multiple of it up to u_max_step
  ivec3 active_brick = ivec3(-1);  // the brick last found active: no refetch while inside it
  int cached = -1;                 // the object whose parameters `ob` holds (rays rarely change object)
  ObjectGpu ob = objects[0];
  ivec3 cube_cell = ivec3(-1);     // the tiling cell whose cube index `cube` holds
  int cube = 0;
  int entry = 0;                   // refine_entry's state
  for (int steps = 0; steps < 16384; ++steps) {
    if (t >= r.t_exit) break;
    vec3 p = r.origin + r.direction * t;
    if (skip_empty(r, p, t_grid, t, dt, active_brick)) continue;
    vec3 uvw = p * u_inv_dims;
    float value = texture(u_volume, uvw).r * u_value_scale_bias.x + u_value_scale_bias.y;
    if (adapt_step(value, t, dt)) continue;
    if (entry == 1) dt = 0.25 * u_step;
    int o = value >= u_min_value ? object_at(p, value) : 0;
    if (o > 0 && o - 1 != cached) {
      cached = o - 1;
      ob = objects[cached];
      cube_cell = ivec3(-1);
    }
    if (o > 0 && (ob.info.x & LIMNER_GPU_VISIBLE) != 0) {
#if LIMNER_TF_2D
      vec4 g = gradient_at(uvw);  // the 2D table needs the gradient first
#else
      vec4 g = vec4(0.5, 0.5, 0.5, 0.0);
#endif
      float alpha = opacity_at(ob, value, g.a);
      if (u_ellipsoid != 0 && (ob.info.x & LIMNER_GPU_CUTAWAY) != 0) {
        float e = length(p * u_ellipsoid_scale - u_ellipsoid_offset);
        alpha *= smoothstep(1.0, 1.0 + u_ellipsoid_falloff, e);
      }
      if (alpha > 0.002) {
        if (refine_entry(r.t_enter, t, dt, entry)) continue;
#if !LIMNER_TF_2D
        g = gradient_at(uvw);
#endif
        vec3 colour = (ob.info.x & LIMNER_GPU_HAS_CUBES) != 0 ? texture_colour(p, ob, cube_cell, cube) : vec3(value);
        colour = shade(ob, colour, g, r.to_viewer, alpha);
        if (composite(acc, colour, alpha)) break;
      }
    }
    t += dt;
  }
  float bg_a = u_background.a;
  vec3 rgb = acc.rgb + (1.0 - acc.a) * u_background.rgb * bg_a;
  float a = acc.a + (1.0 - acc.a) * bg_a;
  frag_colour = vec4(a > 0.0 ? rgb / a : vec3(0.0), a);
}

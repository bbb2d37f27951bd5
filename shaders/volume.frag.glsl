// Direct volume rendering (paper 5.2): front-to-back ray marching in voxel space with
// empty-space skipping over a coarse brick grid, early ray termination, per-object opacity
// tables, lighting, silhouettes and cutaways.
in vec2 v_ndc;
out vec4 frag_colour;

uniform mat4 u_inv_view_proj;  // clip -> world
uniform vec3 u_spacing;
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

void main() {
  vec4 near_h = u_inv_view_proj * vec4(v_ndc, -1.0, 1.0);
  vec4 far_h = u_inv_view_proj * vec4(v_ndc, 1.0, 1.0);
  vec3 near_w = near_h.xyz / near_h.w;
  vec3 ray_w = normalize(far_h.xyz / far_h.w - near_w);
  vec3 ro = near_w / u_spacing;
  vec3 rd = normalize(ray_w / u_spacing);
  vec3 safe_rd = mix(rd, vec3(1e-7), lessThan(abs(rd), vec3(1e-7)));
  vec3 inv_rd = 1.0 / safe_rd;

  // Ray against the volume box, then against each clip plane's kept half-space.
  vec3 t0 = (vec3(0.0) - ro) * inv_rd;
  vec3 t1 = (u_dims - ro) * inv_rd;
  vec3 tmin = min(t0, t1);
  vec3 tmax = max(t0, t1);
  float t_near = max(max(max(tmin.x, tmin.y), tmin.z), 0.0);
  float t_far = min(min(tmax.x, tmax.y), tmax.z);
  for (int i = 0; i < 4; ++i) {
    if (i >= u_clip_count) break;
    float denom = dot(u_clip[i].xyz, rd);
    float num = dot(u_clip[i].xyz, ro) + u_clip[i].w;
    if (abs(denom) < 1e-9) {
      if (num > 0.0) t_far = -1.0;
    } else {
      float t = -num / denom;
      if (denom > 0.0) t_far = min(t_far, t);
      else t_near = max(t_near, t);
    }
  }

  float t_start = t_near;  // where the ray enters the box and the kept half-spaces
#if LIMNER_JITTER
  // Interleaved gradient noise: a fixed offset in [0, 1) step per pixel, so a still view renders
  // the same every time and every ray keeps its own regular sample grid.
  t_near += u_step * fract(52.9829189 * fract(dot(gl_FragCoord.xy, vec2(0.06711056, 0.00583715))));
#endif
  vec3 view_w = -ray_w;
  vec4 acc = vec4(0.0);
  float t = t_near;
  float dt = u_step;  // u_step, or (adaptive) a multiple of it up to u_max_step
  ivec3 active_brick = ivec3(-1);  // the brick last found active: no refetch while inside it
  int cached = -1;                 // the object whose parameters `ob` holds (rays rarely change object)
  ObjectGpu ob = objects[0];
  ivec3 cube_cell = ivec3(-1);     // the tiling cell whose cube index `cube` holds
  int cube = 0;
#if LIMNER_REFINE_ENTRY
  bool refined = false;   // the first contributing sample has been looked for again
  bool refining = false;  // marching the step before it at a quarter step
#endif
  for (int steps = 0; steps < 16384; ++steps) {
    if (t >= t_far) break;
    vec3 p = ro + rd * t;
    ivec3 b = clamp(ivec3(p * u_inv_brick), ivec3(0), u_brick_dims - 1);
    if (u_skipping != 0 && b != active_brick) {
      int d = int(texelFetch(u_skip, b, 0).r);
      if (d == 0) {
        active_brick = b;
      } else {
        vec3 lo = vec3(b - ivec3(d - 1)) * u_brick;
        vec3 hi = vec3(b + ivec3(d)) * u_brick;
        vec3 exits = (mix(lo, hi, step(0.0, rd)) - ro) * inv_rd;
        float t_exit = min(min(exits.x, exits.y), exits.z);
        // Stay on the sample grid of this ray so skipping never changes which samples are taken.
        t = max(t + u_step, t_near + ceil((t_exit - t_near) / u_step) * u_step);
        dt = u_step;
        continue;
      }
    }
    vec3 uvw = p * u_inv_dims;
    float value = texture(u_volume, uvw).r * u_value_scale_bias.x + u_value_scale_bias.y;
#if LIMNER_ADAPTIVE_STEP
    // A long step that lands on a sample that may contribute goes back to the first fine-grid
    // sample after the last empty one: every sample that may contribute is taken at u_step.
    if (value >= u_min_value && dt > u_step) {
      t -= dt - u_step;
      dt = u_step;
      continue;
    }
    dt = value < u_min_value ? min(dt * 2.0, u_max_step) : u_step;
#endif
#if LIMNER_REFINE_ENTRY
    if (refining) dt = 0.25 * u_step;
#endif
    int o = value >= u_min_value ? object_at(p, value) : 0;
    if (o > 0 && o - 1 != cached) {
      cached = o - 1;
      ob = objects[cached];
      cube_cell = ivec3(-1);
    }
    if (o > 0 && (ob.info.x & 1) != 0) {
#if LIMNER_TF_2D
      vec4 g = texture(u_gradient, uvw);  // the 2D table needs the gradient first
#else
      vec4 g = vec4(0.5, 0.5, 0.5, 0.0);
#endif
      float alpha = opacity_at(ob, value, g.a);
      if (u_ellipsoid != 0 && (ob.info.x & 4) != 0) {
        float e = length(p * u_ellipsoid_scale - u_ellipsoid_offset);
        alpha *= smoothstep(1.0, 1.0 + u_ellipsoid_falloff, e);
      }
      if (alpha > 0.002) {
#if LIMNER_REFINE_ENTRY
        // The ray's first sample that shows anything: march the step before it again at a quarter
        // of the step (from the entry face itself when that lies within it), so the depth where a
        // surface is first seen no longer follows the per-pixel jitter, which drew a fine
        // crosshatch on surfaces seen close up, at grazing angles and on cut faces.
        if (!refined) {
          refined = true;
          refining = true;
          float t_lo = t - u_step;
          t = t_lo <= t_start ? t_start : t_lo + 0.25 * u_step;
          continue;
        }
        if (refining) {
          refining = false;
          dt = u_step;
        }
#endif
#if !LIMNER_TF_2D
        g = texture(u_gradient, uvw);
#endif
        vec3 n = g.rgb * 2.0 - 1.0;
        float w = gradient_weight(g.a);
        vec3 colour = vec3(value);
        if ((ob.info.x & 2) != 0) {
#if LIMNER_CUBE_CACHE
          vec3 q = tiling_point(p, ob);
          ivec3 cell = tiling_cell(q);
          if (cell != cube_cell) {
            cube_cell = cell;
            cube = cube_at(cell);
          }
          colour = cube_texel(q, cell, cube, ob);
#else
          colour = cube_colour(p, ob);
#endif
        }
        float lit = ob.shading.x + ob.shading.y * mix(1.0, abs(dot(n, u_light)), w);
        colour *= lit;
        float edge = 1.0 - abs(dot(n, view_w));
        float s = ob.silhouette.w * w * edge * edge;
        colour = mix(colour, ob.silhouette.rgb, s);
        alpha = mix(alpha, min(1.0, alpha * 4.0), s);
        alpha = 1.0 - pow(max(1.0 - alpha, 0.0), u_step);  // opacity per voxel -> per step
        acc.rgb += (1.0 - acc.a) * alpha * clamp(colour, 0.0, 1.0);
        acc.a += (1.0 - acc.a) * alpha;
        if (acc.a > u_termination) {
          // What lies behind is almost always more of the same material: fill the remaining
          // transparency with this sample's colour rather than dropping it.
          acc.rgb += (1.0 - acc.a) * clamp(colour, 0.0, 1.0);
          acc.a = 1.0;
          break;
        }
      }
    }
    t += dt;
  }
  float bg_a = u_background.a;
  vec3 rgb = acc.rgb + (1.0 - acc.a) * u_background.rgb * bg_a;
  float a = acc.a + (1.0 - acc.a) * bg_a;
  frag_colour = vec4(a > 0.0 ? rgb / a : vec3(0.0), a);
}

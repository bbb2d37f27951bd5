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

  vec3 view_w = -ray_w;
  vec4 acc = vec4(0.0);
  float t = t_near;
  ivec3 active_brick = ivec3(-1);  // the brick last found active: no refetch while inside it
  int cached = -1;                 // the object whose parameters `ob` holds (rays rarely change object)
  ObjectGpu ob = objects[0];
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
        continue;
      }
    }
    vec3 uvw = p * u_inv_dims;
    float value = texture(u_volume, uvw).r * u_value_scale_bias.x + u_value_scale_bias.y;
    int o = value >= u_min_value ? object_at(p, value) : 0;
    if (o > 0 && o - 1 != cached) {
      cached = o - 1;
      ob = objects[cached];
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
#if !LIMNER_TF_2D
        g = texture(u_gradient, uvw);
#endif
        vec3 n = g.rgb * 2.0 - 1.0;
        float w = gradient_weight(g.a);
        vec3 colour = (ob.info.x & 2) != 0 ? cube_colour(p, ob) : vec3(value);
        float lit = ob.shading.x + ob.shading.y * mix(1.0, abs(dot(n, u_light)), w);
        colour *= lit;
        float edge = 1.0 - abs(dot(n, view_w));
        float s = ob.silhouette.w * w * edge * edge;
        colour = mix(colour, ob.silhouette.rgb, s);
        alpha = mix(alpha, min(1.0, alpha * 4.0), s);
        alpha = 1.0 - pow(max(1.0 - alpha, 0.0), u_step);  // opacity per voxel -> per step
        acc.rgb += (1.0 - acc.a) * alpha * clamp(colour, 0.0, 1.0);
        acc.a += (1.0 - acc.a) * alpha;
        if (acc.a > u_termination) break;
      }
    }
    t += u_step;
  }
  float bg_a = u_background.a;
  vec3 rgb = acc.rgb + (1.0 - acc.a) * u_background.rgb * bg_a;
  float a = acc.a + (1.0 - acc.a) * bg_a;
  frag_colour = vec4(a > 0.0 ? rgb / a : vec3(0.0), a);
}

// Shared by the slice and volume shaders: textures of the pack, the object parameter block and
// the paper's texture lookup (mask -> object, tiling -> cube, cube -> atlas texel).
// Positions p are in voxel space: voxel i covers [i, i + 1) on each axis.

// The "Objects" block (ObjectGpu, objects[]) and its flags (LIMNER_GPU_*) come before this file,
// from contract.glsl, generated from runtime/src/gpu_layout.h. Per object: silhouette (rgb,
// strength), shading (ambient, diffuse, opacity, render scale), extra (1 / render scale, opacity
// table row coordinate, cube size C, unused), info (flags, atlas set, C, opacity table).

uniform sampler3D u_volume;      // scalar; normalised value = texel * u_value_scale_bias.x + .y
uniform sampler3D u_gradient;    // rgb unit world gradient * 0.5 + 0.5, a = |g| per voxel (0..1)
uniform usampler3D u_labels;     // object index + 1, 0 = background
uniform usampler3D u_tiling;     // cube index per tiling cell
uniform sampler3D u_atlas;       // RGBA8 cube atlas
#if LIMNER_TF_2D
uniform sampler3D u_tf;          // opacity tables: (entries, gradient bins, tables)
#else
uniform sampler2D u_tf;          // opacity tables: (entries, tables)
#endif
uniform usampler2D u_value_lut;  // 1024 x 1: normalised value -> object index + 1

uniform vec3 u_dims;
uniform vec3 u_inv_dims;
uniform vec3 u_spacing;         // voxel size, mm
uniform vec2 u_value_scale_bias;
uniform int u_has_labels;
uniform int u_has_value_objects;
uniform ivec3 u_tiling_dims;
uniform vec3 u_inv_atlas_dims;
uniform float u_slot_size;
uniform float u_atlas_gutter;    // texels of the tiling neighbours' texels around each cube in its slot (0 or 1)
uniform int u_cube_clamp;        // 1: stay half a texel inside each cube (packs without a gutter; comparisons)
uniform int u_layers_per_set;
uniform vec2 u_tf_scale_bias;    // value -> table coordinate (texel centres)
uniform vec2 u_grad_scale_bias;  // gradient magnitude -> table coordinate
uniform vec3 u_light;            // unit direction towards the light, world space
uniform mat3 u_tiling_turn;      // R A: the lattice's rotation times the lookup's axis scale (SPEC.md)
uniform vec3 u_tiling_pivot;     // voxel point it turns about: the volume's centre (0 if axis-aligned)
uniform vec3 u_tiling_centre;    // tiling cell point the pivot maps to (0 if axis-aligned)

float scalar_at(vec3 p) {
  return texture(u_volume, p * u_inv_dims).r * u_value_scale_bias.x + u_value_scale_bias.y;
}

#if LIMNER_BOUNDARY
uniform usampler3D u_boundary;    // BNDY: object index + 1, kBoundaryMixed (128) | margin 1..127

// SPEC.md BNDY: of the objects at the 8 voxel centres around p, the one whose trilinearly
// interpolated signed margin (+m at its own corners, -m at the others) is largest. One fetch
// where the cell holds one object (the mixed flag is clear), 8 only near outlines.
int boundary_object_at(vec3 p) {
  vec3 q = p - 0.5;
  ivec3 base = ivec3(floor(q));
  vec3 f = q - vec3(base);
  ivec3 hi = ivec3(u_dims) - 1;
  uvec2 first = texelFetch(u_boundary, clamp(base, ivec3(0), hi), 0).rg;
  if (first.g < 128u) return int(first.r);
  // Corners 0..3 in the a-vectors, 4..7 in the b-vectors: labels and weight * margin. The
  // interpolated signed margin of label l is 2 S(l) - sum(w m), S(l) = sum of w m over the
  // corners holding l, so the winner is the label with the largest S(l).
  ivec4 la, lb;
  vec4 wa, wb;
  for (int c = 0; c < 8; ++c) {
    ivec3 corner = ivec3(c & 1, (c >> 1) & 1, c >> 2);
    uvec2 t = texelFetch(u_boundary, clamp(base + corner, ivec3(0), hi), 0).rg;
    vec3 w = mix(1.0 - f, f, vec3(corner));
    float wm = w.x * w.y * w.z * float(t.g & 127u);
    if (c < 4) {
      la[c] = int(t.r);
      wa[c] = wm;
    } else {
      lb[c - 4] = int(t.r);
      wb[c - 4] = wm;
    }
  }
  int best = la.x;
  float best_score = -1.0;
  for (int i = 0; i < 8; ++i) {
    int l = i < 4 ? la[i] : lb[i - 4];
    float score = dot(vec4(equal(la, ivec4(l))), wa) + dot(vec4(equal(lb, ivec4(l))), wb);
    if (score > best_score) {
      best_score = score;
      best = l;
    }
  }
  return best;
}
#endif

// Object index + 1 at p (0 = none): the boundary field, else the mask's nearest voxel, else the
// value range of unsegmented objects.
int object_at(vec3 p, float value) {
  int o = 0;
#if LIMNER_BOUNDARY
  o = boundary_object_at(p);
#else
  if (u_has_labels != 0) {
    ivec3 voxel = clamp(ivec3(floor(p)), ivec3(0), ivec3(u_dims) - 1);
    o = int(texelFetch(u_labels, voxel, 0).r);
  }
#endif
  if (o == 0 && u_has_value_objects != 0) {
    int n = clamp(int(value * 1024.0), 0, 1023);
    o = int(texelFetch(u_value_lut, ivec2(n, 0), 0).r);
  }
  return o;
}

// Paper 5.2: the cube from the tiling at p scaled by the render scale, then the texel inside
// that cube's atlas slot. With a gutter the slot holds the neighbours' texels around the cube,
// so filtering across a cube face reads what the tiling puts there: one continuous texture.
// Without (1.0 packs) the lookup stays half a texel inside the cube so it never bleeds.
ivec3 tiling_cell(vec3 q) { return clamp(ivec3(floor(q)), ivec3(0), u_tiling_dims - 1); }
int cube_at(ivec3 cell) { return int(texelFetch(u_tiling, cell, 0).r); }

// The atlas texel of `cube` at q (tiling-cell units) inside `cell`.
vec3 cube_texel(vec3 q, ivec3 cell, int cube, ObjectGpu ob) {
  float c = ob.extra.z;
  vec3 f = clamp(q - vec3(cell), vec3(0.0), vec3(1.0)) * c;
  vec3 local = (u_cube_clamp != 0 ? clamp(f, vec3(0.5), vec3(c - 0.5)) : f) + u_atlas_gutter;
  int layer = ob.info.y * u_layers_per_set + cube / 16;
  vec3 origin = vec3(float(cube % 4), float((cube / 4) % 4), float(layer)) * u_slot_size;
  return texture(u_atlas, (origin + local) * u_inv_atlas_dims).rgb;
}

// Tiling-cell coordinates of voxel point p (SPEC.md "Texture lookup"): an oblique lattice keeps
// every slice a viewer picks by axis off the planes of cube faces.
vec3 tiling_point(vec3 p, ObjectGpu ob) { return u_tiling_turn * (p - u_tiling_pivot) * ob.extra.x + u_tiling_centre; }

vec3 cube_colour(vec3 p, ObjectGpu ob) {
  vec3 q = tiling_point(p, ob);
  ivec3 cell = tiling_cell(q);
  return cube_texel(q, cell, cube_at(cell), ob);
}

float opacity_at(ObjectGpu ob, float value, float gradient_magnitude) {
#if LIMNER_TF_2D
  vec3 coord = vec3(value * u_tf_scale_bias.x + u_tf_scale_bias.y,
                    gradient_magnitude * u_grad_scale_bias.x + u_grad_scale_bias.y, ob.extra.y);
#else
  vec2 coord = vec2(value * u_tf_scale_bias.x + u_tf_scale_bias.y, ob.extra.y);
#endif
  return texture(u_tf, coord).r * ob.shading.z;
}

// The shading gradient at a volume point (texture coordinates), as GRAD encodes it, from central
// differences of the filtered volume: six fetches. A slice takes it (one sample a pixel, so the
// gradient texture is not needed until the first volume frame); the volume, with hundreds of
// samples a pixel, reads the gradient texture, unless bench/gradients' switch says otherwise.
float volume_value(vec3 uvw) { return texture(u_volume, uvw).r * u_value_scale_bias.x + u_value_scale_bias.y; }
vec4 gradient_from_volume(vec3 uvw) {
  vec3 d = u_inv_dims;
  vec3 g = 0.5 * vec3(volume_value(uvw + vec3(d.x, 0.0, 0.0)) - volume_value(uvw - vec3(d.x, 0.0, 0.0)),
                      volume_value(uvw + vec3(0.0, d.y, 0.0)) - volume_value(uvw - vec3(0.0, d.y, 0.0)),
                      volume_value(uvw + vec3(0.0, 0.0, d.z)) - volume_value(uvw - vec3(0.0, 0.0, d.z)));
  vec3 world = g / u_spacing;
  float l = length(world);
  return vec4((l > 0.0 ? world / l : vec3(0.0)) * 0.5 + 0.5, min(length(g), 1.0));
}
#ifdef LIMNER_SHADER_GRADIENTS
vec4 gradient_at(vec3 uvw) { return gradient_from_volume(uvw); }
#else
vec4 gradient_at(vec3 uvw) { return texture(u_gradient, uvw); }
#endif

// Gradient weight: homogeneous regions (tiny gradients) get no directional shading.
float gradient_weight(float magnitude) { return smoothstep(0.01, 0.06, magnitude); }

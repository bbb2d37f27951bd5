// GRAD derived at load (format/SPEC.md "GRAD"): the texels of one z layer of the gradient
// texture, drawn into that layer. The values are rounded to 1/65535 first, as the baker's
// reference (compute_gradients) rounds them, so a derived texture matches a stored one.
uniform sampler3D u_volume;       // as uploaded for rendering
uniform vec2 u_value_scale_bias;  // texel -> normalised value
uniform ivec3 u_volume_size;      // the volume's dims
uniform int u_layer;              // z of the layer drawn
uniform vec3 u_inv_spacing;       // 1 / voxel size, for the world-space direction
out vec4 frag_colour;

float value_at(ivec3 p) {
  float v = texelFetch(u_volume, p, 0).r * u_value_scale_bias.x + u_value_scale_bias.y;
  return floor(clamp(v, 0.0, 1.0) * 65535.0 + 0.5) / 65535.0;
}

// Central difference along `step` (a unit axis), one-sided of width 1 at the volume's faces and 0
// on an axis of one voxel.
float difference(ivec3 p, ivec3 step, int coordinate, int size) {
  int below = max(coordinate - 1, 0), above = min(coordinate + 1, size - 1);
  if (above == below) return 0.0;
  return (value_at(p + step * (above - coordinate)) - value_at(p - step * (coordinate - below))) /
         float(above - below);
}

void main() {
  ivec3 p = ivec3(ivec2(gl_FragCoord.xy), u_layer);
  vec3 g = vec3(difference(p, ivec3(1, 0, 0), p.x, u_volume_size.x),
                difference(p, ivec3(0, 1, 0), p.y, u_volume_size.y),
                difference(p, ivec3(0, 0, 1), p.z, u_volume_size.z));
  vec3 world = g * u_inv_spacing;
  float length_world = length(world);
  vec3 unit = length_world > 0.0 ? world / length_world : vec3(0.0);
  frag_colour = vec4(unit * 0.5 + 0.5, min(length(g), 1.0));
}

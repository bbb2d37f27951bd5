// Illustrative slice (paper 5.1): any plane through the volume, coloured by the cube textures
// of the object at each point, with relief lighting from the scalar volume's gradient.
in vec2 v_ndc;
out vec4 frag_colour;

uniform vec3 u_plane_center;  // world
uniform vec3 u_plane_u;       // world offset at ndc.x = 1
uniform vec3 u_plane_v;       // world offset at ndc.y = 1
uniform vec4 u_background;
uniform int u_object_ids;     // measurement: the object index + 1 as red / 255

const float kSliceRelief = 0.12;  // the emboss amplitude at a slope facing the light, times diffuse

void main() {
  vec3 world = u_plane_center + v_ndc.x * u_plane_u + v_ndc.y * u_plane_v;
  vec3 p = world / u_spacing;
  if (any(lessThan(p, vec3(0.0))) || any(greaterThanEqual(p, u_dims))) {
    frag_colour = u_background;
    return;
  }
  float value = scalar_at(p);
  int o = object_at(p, value);
  if (u_object_ids != 0) {
    frag_colour = vec4(float(o) / 255.0, 0.0, 0.0, 1.0);
    return;
  }
  vec3 colour = vec3(value);
  float ambient = 0.4;
  float diffuse = 0.6;
  if (o > 0 && (objects[o - 1].info.x & LIMNER_GPU_VISIBLE) != 0) {
    int k = o - 1;
    if ((objects[k].info.x & LIMNER_GPU_HAS_CUBES) != 0) colour = cube_colour(p, objects[k]);
    ambient = objects[k].shading.x;
    diffuse = objects[k].shading.y;
  }
  vec4 g = gradient_from_volume(p * u_inv_dims);
  vec3 n = -(g.rgb * 2.0 - 1.0);  // outward from denser material, like a surface normal
  // Relief (paper 5.1) as an emboss: a slope facing the light is lighter and one facing away
  // darker by as much, so a textured region keeps its example's mean brightness (a Lambert term
  // would darken every gradient of the scan).
  float relief = 1.0 + kSliceRelief * dot(n, u_light) * gradient_weight(g.a);
  frag_colour = vec4(clamp(colour * (ambient + diffuse * relief), 0.0, 1.0), 1.0);
}

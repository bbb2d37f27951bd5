// A CPU reference of the slice lookup (written from format/SPEC.md "Texture lookup") against GPU
// slice images of the fixture, for an axis plane and an oblique plane.
#include <algorithm>
#include <array>
#include <cmath>

#include "gl_env.h"

namespace limner::test {
namespace {

struct V3 {
  double x, y, z;
};
V3 operator+(V3 a, V3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(V3 a, double s) { return {a.x * s, a.y * s, a.z * s}; }
V3 cross(V3 a, V3 b) { return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x}; }
V3 unit(V3 a) {
  const double l = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return a * (1.0 / l);
}

// GL trilinear filtering with clamp-to-edge over the RGBA8 atlas at texel coordinates t.
void sample_atlas(const Fixture& f, V3 t, double out[3]) {
  const int dims[3] = {16, 16, 8};
  const double c[3] = {t.x - 0.5, t.y - 0.5, t.z - 0.5};
  int i0[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = int(std::floor(c[a]));
    w[a] = c[a] - i0[a];
  }
  for (int ch = 0; ch < 3; ++ch) out[ch] = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1;
    int idx[3];
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      idx[a] = std::clamp(i0[a] + bit, 0, dims[a] - 1);
      weight *= bit ? w[a] : 1 - w[a];
    }
    const uint8_t* texel = &f.atlas[((size_t(idx[2]) * 16 + idx[1]) * 16 + idx[0]) * 4];
    for (int ch = 0; ch < 3; ++ch) out[ch] += weight * texel[ch];
  }
}

// Reference colour of world point p (mm); false where the reference is ambiguous (object or
// tiling-cell boundaries within float precision, or outside the objects).
bool reference(const Fixture& f, V3 p, double out[3]) {
  const double coords[3] = {p.x / f.spacing[0], p.y / f.spacing[1], p.z / f.spacing[2]};  // voxels
  double scale[3] = {1, 1, 1};  // A: spacing over the voxels' mean edge in a metric pack
  if (f.metric_lookup)
    for (int a = 0; a < 3; ++a)
      scale[a] = f.spacing[size_t(a)] / std::cbrt(double(f.spacing[0]) * f.spacing[1] * f.spacing[2]);
  int voxel[3];
  for (int a = 0; a < 3; ++a) {
    if (coords[a] < 0 || coords[a] >= 32) return false;
    voxel[a] = int(std::floor(coords[a]));
    const double frac = coords[a] - voxel[a];
    if (frac < 1e-3 || frac > 1 - 1e-3) return false;  // a voxel face: which side is a rounding matter
  }
  const uint8_t label = f.labels[(size_t(voxel[2]) * 32 + voxel[1]) * 32 + voxel[0]];
  if (label == 0) return false;
  const auto& o = f.objects[label - 1];
  const double r = o.render_scale, C = o.cube_size;
  double q[3];
  for (int a = 0; a < 3; ++a) {
    q[a] = scale[a] * coords[a] / r;
    if (f.oblique_tiling) {  // R A (p - X/2) / r + T/2, X = 32 voxels, T = 8 cells
      q[a] = 4;
      for (int j = 0; j < 3; ++j) q[a] += pack::kObliqueTiling[a][j] / 79.0 * scale[j] * (coords[j] - 16) / r;
    }
  }
  int cell[3];
  double local[3];
  for (int a = 0; a < 3; ++a) {
    const double fl = std::floor(q[a]);
    if (q[a] - fl < 1e-3 || q[a] - fl > 1 - 1e-3) return false;
    cell[a] = std::clamp(int(fl), 0, 7);
    local[a] = std::clamp(std::clamp(q[a] - cell[a], 0.0, 1.0) * C, 0.5, C - 0.5);
  }
  const uint16_t cube = f.tiling[(size_t(cell[2]) * 8 + cell[1]) * 8 + cell[0]];
  const auto slot = pack::atlas_slot(o.atlas_set, cube, f.slot, 1);
  sample_atlas(f, {slot.x + local[0], slot.y + local[1], slot.z + local[2]}, out);
  return true;
}

void compare_plane(V3 normal, V3 point, int width, int height, bool oblique_tiling = false,
                   std::array<float, 3> spacing = {1, 1, 1}) {
  FixtureOptions options;
  options.oblique_tiling = oblique_tiling;
  options.metric_lookup = spacing != std::array<float, 3>{1, 1, 1};
  options.spacing = spacing;
  options.ambient = 1;  // lighting off: the image is the lookup alone
  options.diffuse = 0;
  const Fixture f = make_fixture(options);
  const Image img = render_pack(f.pack, width, height, [&](limner_renderer* r) {
    ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
    const float plane_point[3] = {float(point.x), float(point.y), float(point.z)},
                n[3] = {float(normal.x), float(normal.y), float(normal.z)};
    ASSERT_EQ(limner_set_plane(r, plane_point, n), LIMNER_OK);
  });
  ASSERT_EQ(img.width, width);
  // The slice view's image axes (runtime.md): u = normalize(hint x n), v = n x u, zoom 1 frames
  // the largest extent (32 mm, whatever the spacing below) across the shorter image side.
  const V3 n = unit(normal);
  const V3 hint = std::fabs(n.z) > 0.9 ? V3{0, 1, 0} : V3{0, 0, 1};
  const V3 u = unit(cross(hint, n)), v = cross(n, u);
  // Image centre: the volume centre projected onto the plane.
  const V3 c0{16.0 * spacing[0], 16.0 * spacing[1], 16.0 * spacing[2]};
  const double along = (c0.x - point.x) * n.x + (c0.y - point.y) * n.y + (c0.z - point.z) * n.z;
  const V3 centre = c0 + n * -along;
  const double aspect = double(width) / height, base = 16;
  const double half_u = aspect >= 1 ? base * aspect : base, half_v = aspect >= 1 ? base : base / aspect;
  int compared = 0, within = 0;
  double error_sum = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const double nx = 2.0 * (x + 0.5) / width - 1, ny = 1 - 2.0 * (y + 0.5) / height;
      const V3 p = centre + u * (nx * half_u) + v * (ny * half_v);
      double ref[3];
      if (!reference(f, p, ref)) continue;
      const uint8_t* got = img.at(x, y);
      double worst = 0;
      for (int c = 0; c < 3; ++c) worst = std::max(worst, std::fabs(got[c] - ref[c]));
      ++compared;
      error_sum += worst;
      within += worst <= 3.0;
    }
  EXPECT_GT(compared, width * height / 8);  // the two balls cover about a quarter of the image
  EXPECT_GE(within, compared * 99 / 100) << "pixels within 3/255 of the reference: " << within << " of " << compared;
  EXPECT_LT(error_sum / std::max(compared, 1), 1.0);
}

TEST(SliceReference, AxialPlaneMatchesCpuLookup) { compare_plane({0, 0, 1}, {16, 16, 16.3}, 96, 64); }
TEST(SliceReference, CoronalPlaneMatchesCpuLookup) { compare_plane({0, 1, 0}, {16, 15.6, 16}, 64, 64); }
TEST(SliceReference, ObliquePlaneMatchesCpuLookup) { compare_plane({1, 1, 2}, {16, 16, 16}, 80, 80); }
TEST(SliceReference, ObliqueTilingMatchesCpuLookup) {
  compare_plane({0, 0, 1}, {16, 16, 16.3}, 96, 64, true);
  compare_plane({1, 1, 2}, {16, 16, 16}, 80, 80, true);
}

// Voxels half as deep along z: the metric lookup keeps texels cubes in mm, so the texture is not
// squashed along z; the reference follows SPEC.md's A = diag(s) / cbrt(sx sy sz).
TEST(SliceReference, MetricLookupOnAnisotropicVoxelsMatchesCpuLookup) {
  const std::array<float, 3> thin_z{1, 1, 0.5f};
  compare_plane({0, 1, 0}, {16, 15.6, 8}, 64, 64, false, thin_z);
  compare_plane({1, 1, 2}, {16, 16, 8}, 80, 80, true, thin_z);
}

TEST(SliceReference, ReliefLightingFollowsTheGradient) {
  const Fixture f = make_fixture();  // default lighting: ambient 0.35, diffuse 0.65
  auto lit_from = [&](float lx) {
    return render_pack(f.pack, 64, 64, [lx](limner_renderer* r) {
      ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
      const float light[3] = {lx, 0, 0.3f};
      ASSERT_EQ(limner_set_light(r, light, 1), LIMNER_OK);
    });
  };
  const Image from_left = lit_from(-1), from_right = lit_from(1);
  // The red ball's left rim (x ~ 3.5 mm -> column 7) faces -x: brighter when lit from the left.
  // Column 7 mirrors column 56 (64 - 1 - 7) on the green ball's right rim.
  // The emboss at full weight lightens by 1 + 0.12 * 0.65 * dot(n, L) and darkens by as much: at
  // most 1.17 times brighter facing the light than facing away; the rim faces it at an angle.
  auto brightness = [](const Image& img, int x, int y) {
    const uint8_t* p = img.at(x, y);
    return p[0] + p[1] + p[2];
  };
  EXPECT_GT(brightness(from_left, 7, 32), 1.08 * brightness(from_right, 7, 32));
  EXPECT_GT(brightness(from_right, 56, 32), 1.08 * brightness(from_left, 56, 32));
}

}  // namespace
}  // namespace limner::test

// The GPU slice of a textured object against a CPU reference of the composed texture, sampled at
// the same points: they agree across cube faces, edges and corners too (the atlas gutter), and
// the same pack without a gutter does not agree next to cube boundaries (the test can fail).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "../cubes/synthetic.h"
#include "gl_env.h"
#include "limner/cubes.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"

namespace limner::test {
namespace {

constexpr int kN = 48;  // 48^3 volume

// Cubes of C^3 texels drawn at r voxels per cube: C / r texels per voxel.
struct Scale {
  int C, r;
  int texels() const { return kN * C / r; }  // the composed texture's edge
};

template <class T>
std::span<const std::byte> bytes(const std::vector<T>& v) {
  return {reinterpret_cast<const std::byte*>(v.data()), v.size() * sizeof(T)};
}

struct Textured {
  std::vector<std::byte> pack;
  Volume composed;  // the tiled texture at one texel per voxel, from the atlas' 8-bit texels
};

Textured textured_pack(const CubeSet& cubes, const Tiling& tiling, int gutter, Scale sc) {
  Textured t;
  const int kC = sc.C;
  const CubeSet* sets[] = {&cubes};
  const int slot = kC + 2 * gutter;
  auto atlas = pack_atlas_rgba8(sets, slot, gutter);
  EXPECT_TRUE(atlas.ok());
  const auto adims = atlas_dims(1, slot, 2);
  auto back = unpack_atlas_set(*atlas, adims, slot, 2, 0, kC, gutter);
  EXPECT_TRUE(back.ok());
  const int64_t T = sc.texels();
  auto composed = compose(*back, tiling, {T, T, T}, float(kC));
  EXPECT_TRUE(composed.ok());
  t.composed = std::move(*composed);

  PackWriter w;
  std::vector<uint8_t> volume(size_t(kN) * kN * kN, 100);
  SectionShape vs;
  vs.element_type = pack::kElemU8;
  vs.rank = 3;
  vs.dims[0] = vs.dims[1] = vs.dims[2] = kN;
  vs.value_range[0] = 0, vs.value_range[1] = 200;
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vs, bytes(volume)).ok());
  const StoredVolume stored{{kN, kN, kN}, {1, 1, 1}, pack::kElemU8, 0, 200, bytes(volume)};
  EXPECT_TRUE(add_gpu_sections(w, stored, {}, pack::kCodecZstd, pack::kGradientsStored).ok());
  SectionShape ts;
  ts.element_type = pack::kElemU8;
  ts.rank = 3;
  for (int a = 0; a < 3; ++a) ts.dims[a] = tiling.dims[size_t(a)];
  ts.params[pack::kTilingColours] = 2;
  std::vector<uint8_t> cells(tiling.cells.begin(), tiling.cells.end());
  EXPECT_TRUE(w.add(pack::kKindTiling, 0, ts, bytes(cells)).ok());
  SectionShape as;
  as.element_type = pack::kElemU8;
  as.channels = 4;
  as.rank = 3;
  for (int a = 0; a < 3; ++a) as.dims[a] = adims[size_t(a)];
  as.params[pack::kAtlasSlotSize] = uint32_t(slot);
  as.params[pack::kAtlasSetCount] = 1;
  as.params[pack::kAtlasColours] = 2;
  as.params[pack::kAtlasLayersPerSet] = 1;
  as.params[pack::kAtlasGutter] = uint32_t(gutter);
  EXPECT_TRUE(w.add(pack::kKindAtlas, 0, as, bytes(*atlas)).ok());
  std::vector<pack::ObjectParams> objects(1);
  pack::ObjectParams& o = objects[0];
  std::memset(&o, 0, sizeof o);
  o.flags = pack::kObjectVisible | pack::kObjectHasCubes | pack::kObjectByValueRange;
  std::strncpy(o.name, "tissue", sizeof o.name - 1);
  o.value_min = 50, o.value_max = 150;
  o.render_scale = float(sc.r);
  o.ambient = 1, o.diffuse = 0;  // lighting off: the image is the lookup alone
  o.opacity = 1;
  o.cube_size = kC;
  SectionShape os;
  os.element_type = pack::kElemStruct;
  os.rank = 1;
  os.dims[0] = 1;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, os, bytes(objects)).ok());
  SectionShape fs;
  fs.element_type = pack::kElemF32;
  fs.rank = 2;
  fs.dims[0] = 16, fs.dims[1] = 1;
  fs.value_range[1] = 1;
  std::vector<float> table(16, 1.0f);
  EXPECT_TRUE(w.add(pack::kKindOpacity, 0, fs, bytes(table)).ok());
  t.pack = w.finish_memory();
  return t;
}

// GL-style trilinear sample of the composed texture at texel coordinates p (centres at +0.5),
// clamped to the texture's border.
void sample(const Volume& v, const double p[3], double out[3]) {
  const int n = int(v.grid.dims[0]);
  int i0[3];
  double w[3];
  for (int a = 0; a < 3; ++a) {
    const double c = std::clamp(p[a] - 0.5, 0.0, double(n - 1));
    i0[a] = std::min(int(c), n - 2);
    w[a] = c - i0[a];
  }
  for (int k = 0; k < 3; ++k) out[k] = 0;
  for (int corner = 0; corner < 8; ++corner) {
    double weight = 1;
    size_t idx = 0, stride = 1;
    for (int a = 0; a < 3; ++a) {
      const int bit = (corner >> a) & 1;
      weight *= bit ? w[a] : 1 - w[a];
      idx += size_t(i0[a] + bit) * stride;
      stride *= size_t(n);
    }
    for (int k = 0; k < 3; ++k) out[k] += weight * v.data[idx * 3 + size_t(k)] * 255.0;
  }
}

struct Agreement {
  int compared = 0, within = 0;
  double mean = 0, mean_near_boundary = 0;
};

// An axial slice at z = 20.3 (between texel centres), 4 px per voxel, against the reference.
Agreement compare(const Textured& t, Scale sc) {
  const double texels_per_voxel = double(sc.C) / sc.r;
  const int size = 192;
  const double z = 20.3;
  const Image img = render_pack(t.pack, size, size, [&](limner_renderer* r) {
    ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
    const float point[3] = {24, 24, float(z)}, normal[3] = {0, 0, 1};
    ASSERT_EQ(limner_set_plane(r, point, normal), LIMNER_OK);
  });
  Agreement a;
  int near = 0;
  if (img.width != size) return a;
  // Slice axes (runtime.md): u = normalize(hint x n) = +x for n = +z with hint +y, v = n x u = +y;
  // zoom 1 frames the largest extent (48) across the image.
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      const double p[3] = {24 + (2.0 * (x + 0.5) / size - 1) * 24, 24 + (1 - 2.0 * (y + 0.5) / size) * 24, z};
      // At the texture's own border the reference clamps while the gutter continues the texture
      // as a neighbour would: both are right, so the outer half texel is not compared.
      const double tp[3] = {p[0] * texels_per_voxel, p[1] * texels_per_voxel, p[2] * texels_per_voxel};
      if (std::min(tp[0], tp[1]) < 0.5 || std::max(tp[0], tp[1]) > sc.texels() - 0.5) continue;
      double ref[3];
      sample(t.composed, tp, ref);
      const uint8_t* got = img.at(x, y);
      double worst = 0;
      for (int k = 0; k < 3; ++k) worst = std::max(worst, std::fabs(got[k] - ref[k]));
      ++a.compared;
      a.within += worst <= 2.0;
      a.mean += worst;
      // Within half a texel of a cube face in x or y: where filtering crosses into the neighbour.
      const double fx = std::fmod(tp[0], sc.C), fy = std::fmod(tp[1], sc.C);
      if (std::min(fx, sc.C - fx) < 0.5 || std::min(fy, sc.C - fy) < 0.5) {
        a.mean_near_boundary += worst;
        ++near;
      }
    }
  a.mean /= std::max(a.compared, 1);
  a.mean_near_boundary /= std::max(near, 1);
  return a;
}

void expect_seamless(Scale sc) {
  const Volume sample = smooth_field(3 * sc.C, 3, 11, 0.9);
  CubeSynthesisOptions o;
  o.cube_size = sc.C;
  auto cubes = synthesize_cubes(sample, o);
  ASSERT_TRUE(cubes.ok()) << cubes.error().message;
  const uint32_t cells = uint32_t(kN / sc.r);
  auto tiling = make_tiling({cells, cells, cells}, 2, 5);
  ASSERT_TRUE(tiling.ok());
  const Agreement with = compare(textured_pack(*cubes, *tiling, 1, sc), sc);
  EXPECT_GT(with.compared, 180 * 180);
  EXPECT_GE(with.within, with.compared * 99 / 100) << "pixels within 2/255: " << with.within << " of " << with.compared;
  // llvmpipe filters with 8-bit weights: about 0.6/255 everywhere, and no more next to cube faces.
  EXPECT_LT(with.mean, 0.8);
  EXPECT_LT(with.mean_near_boundary, with.mean + 0.2);
  // Without the gutter (the 1.0 layout) the lookup stops half a texel short of every cube face.
  const Agreement without = compare(textured_pack(*cubes, *tiling, 0, sc), sc);
  std::printf(
      "C %d, %d voxels per cube: mean |GPU - reference| (1/255) %.3f overall, %.3f next to cube faces; "
      "without the gutter %.3f / %.3f\n",
      sc.C, sc.r, with.mean, with.mean_near_boundary, without.mean, without.mean_near_boundary);
  EXPECT_GT(without.mean_near_boundary, 3 * std::max(with.mean_near_boundary, 0.3))
      << "near cube faces: " << without.mean_near_boundary << " without the gutter, " << with.mean_near_boundary
      << " with";
}

TEST(Seamless, SliceEqualsTheComposedTextureAcrossCubeBoundaries) { expect_seamless({8, 8}); }
TEST(Seamless, TwoTexelsPerVoxelToo) { expect_seamless({16, 8}); }

}  // namespace
}  // namespace limner::test

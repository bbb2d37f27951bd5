// Smooth outlines from the BNDY boundary field (format/SPEC.md "BNDY"), rendered on llvmpipe:
// thin objects keep their area on a slice, and a pack without the field (or with the
// nearest-objects switch) renders exactly as the label lookup did.
#include <cmath>
#include <cstring>
#include <string>

#include "gl_env.h"
#include "limner/boundary_field.h"
#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "renderer_flags.h"

namespace limner::test {
namespace {

constexpr uint32_t kN = 40;
constexpr int kPx = 8;  // pixels per voxel
enum : uint8_t { kSphere = 1, kSheet = 2, kRod = 3, kTilted = 4 };

// A sphere (r 6), a 1-voxel sheet x = 30, a 2 x 2 voxel rod along z, a 1-voxel sheet tilted
// 1 : 2 to the grid; all cross the axial slices.
std::vector<uint8_t> shapes() {
  std::vector<uint8_t> objects(size_t(kN) * kN * kN, 0);
  for (uint32_t z = 0; z < kN; ++z)
    for (uint32_t y = 0; y < kN; ++y)
      for (uint32_t x = 0; x < kN; ++x) {
        const double dx = x + 0.5 - 12, dy = y + 0.5 - 12, dz = z + 0.5 - 20;
        uint8_t& o = objects[(size_t(z) * kN + y) * kN + x];
        if (dx * dx + dy * dy + dz * dz < 36) o = kSphere;
        if (x == 30 && y >= 4 && y < 36 && z >= 5 && z < 35) o = kSheet;
        if (x >= 10 && x <= 11 && y >= 30 && y <= 31) o = kRod;
        if (std::floor(x - 0.5 * y) == 22 && y >= 2 && y < 20 && z >= 5 && z < 35) o = kTilted;
      }
  return objects;
}

std::span<const std::byte> bytes(const auto& v) { return std::as_bytes(std::span(v)); }

std::vector<std::byte> shapes_pack(bool with_boundary, bool tamper = false) {
  const std::vector<uint8_t> objects = shapes();
  const std::array<uint32_t, 3> dims{kN, kN, kN};
  PackWriter w;
  SectionShape vol;
  vol.element_type = pack::kElemU8, vol.rank = 3, vol.dims[0] = vol.dims[1] = vol.dims[2] = kN;
  vol.value_range[0] = 0, vol.value_range[1] = 255;
  std::vector<uint8_t> volume(objects.size());
  for (size_t i = 0; i < volume.size(); ++i) volume[i] = uint8_t(40 + 50 * objects[i]);
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vol, bytes(volume)).ok());
  std::vector<pack::ObjectParams> params(4);
  for (uint32_t i = 0; i < 4; ++i) {
    std::memset(&params[i], 0, sizeof params[i]);
    params[i].label = i + 1;
    params[i].flags = pack::kObjectVisible;
    std::snprintf(params[i].name, sizeof params[i].name, "shape%u", i + 1);
    params[i].render_scale = 1, params[i].ambient = 1, params[i].opacity = 1;
  }
  SectionShape mask = vol;
  mask.element_type = pack::kElemBytes, mask.value_range[1] = 0;
  EXPECT_TRUE(w.add(pack::kKindMask, 0, mask, bytes(mask_stream(objects, dims, params)), pack::kCodecZstd).ok());
  const StoredVolume stored{dims, {1, 1, 1}, pack::kElemU8, 0, 255, bytes(volume)};
  EXPECT_TRUE(add_gpu_sections(w, stored, objects, pack::kCodecZstd, pack::kGradientsStored).ok());
  SectionShape objs;
  objs.element_type = pack::kElemStruct, objs.dims[0] = 4;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, objs, bytes(params)).ok());
  if (with_boundary) {
    BoundaryFieldResult field = make_boundary_field(dims, objects);
    if (tamper) field.texels[1000].object = kRod;  // voxel 1000 is background in MASK
    SectionShape b = vol;
    b.channels = 2, b.value_range[1] = 4;
    EXPECT_TRUE(w.add(pack::kKindBoundary, 0, b, bytes(field.texels), pack::kCodecZstd).ok());
  }
  return w.finish_memory();
}

// Object ids of axial slice z through voxel centre k at 8 px per voxel (pixel edges on voxel faces).
Image id_slice(const std::vector<std::byte>& pack, uint32_t flags, float z) {
  limner_renderer_options options{};
  options.flags = flags | LIMNER_RENDERER_OBJECT_IDS;
  return render_pack(
      pack, kN * kPx, kN * kPx,
      [&](limner_renderer* r) {
        ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
        ASSERT_EQ(limner_set_plane_axis(r, 2, z / float(kN)), LIMNER_OK);
      },
      &options);
}

std::array<double, 5> areas(const Image& img) {  // in voxels
  std::array<double, 5> a{};
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) a[std::min<size_t>(img.at(x, y)[0], 4)] += 1.0 / (kPx * kPx);
  return a;
}

TEST(Outline, ThinObjectsKeepTheirSliceArea) {
  const auto smooth = shapes_pack(true);
  for (float z : {20.5f, 12.5f}) {
    const auto voxel = areas(id_slice(smooth, LIMNER_RENDERER_NEAREST_OBJECTS, z));
    const auto drawn = areas(id_slice(smooth, 0, z));
    for (int o : {kSphere, kSheet, kRod, kTilted}) {
      if (voxel[size_t(o)] == 0) continue;  // the sphere misses z = 12.5
      EXPECT_NEAR(drawn[size_t(o)] / voxel[size_t(o)], 1.0, o == kRod ? 0.12 : 0.05)
          << "object " << o << " at z " << z << ": " << drawn[size_t(o)] << " px^2/64 vs " << voxel[size_t(o)]
          << " voxels";
    }
  }
}

TEST(Outline, TheFieldReportsEachOfItsPassesAndTheyChangeNothing) {
  // The bake's progress bar counts the field's passes: exactly steps() of them, and listening
  // must not change a texel.
  const std::vector<uint8_t> objects = shapes();
  const std::array<uint32_t, 3> dims{kN, kN, kN};
  BoundaryFieldOptions counted;
  int steps = 0;
  counted.step_done = [&] { ++steps; };
  const BoundaryFieldResult with = make_boundary_field(dims, objects, counted);
  const BoundaryFieldResult without = make_boundary_field(dims, objects);
  EXPECT_EQ(steps, counted.steps());
  ASSERT_EQ(with.texels.size(), without.texels.size());
  EXPECT_EQ(std::memcmp(with.texels.data(), without.texels.data(), with.texels.size() * sizeof(with.texels[0])), 0);
}

TEST(Outline, OutlinesLeaveTheVoxelGrid) {
  // The sphere's outline: with nearest labels every boundary edge lies on a voxel face line.
  const auto pack = shapes_pack(true);
  for (uint32_t flags : {uint32_t(LIMNER_RENDERER_NEAREST_OBJECTS), 0u}) {
    const Image img = id_slice(pack, flags, 20.5f);
    int edges = 0, on_grid = 0;
    for (int y = 0; y + 1 < 24 * kPx; ++y)  // the sphere's quarter of the image
      for (int x = 0; x + 1 < 24 * kPx; ++x) {
        const int o = img.at(x, y)[0];
        if (img.at(x + 1, y)[0] != o) ++edges, on_grid += (x + 1) % kPx == 0;
        if (img.at(x, y + 1)[0] != o) ++edges, on_grid += (y + 1) % kPx == 0;
      }
    ASSERT_GT(edges, 100);
    if (flags)
      EXPECT_EQ(on_grid, edges);
    else
      EXPECT_LT(double(on_grid) / edges, 0.3) << on_grid << " of " << edges;
  }
}

TEST(Outline, WithoutTheFieldRendersExactlyAsTheLabelLookup) {
  // A pack without BNDY takes the unchanged label path; the switch makes a pack with BNDY do the same.
  const auto plain = shapes_pack(false), smooth = shapes_pack(true);
  limner_renderer_options nearest{};
  nearest.flags = LIMNER_RENDERER_NEAREST_OBJECTS;
  auto slice = [](limner_renderer* r) {
    ASSERT_EQ(limner_set_mode(r, LIMNER_MODE_SLICE), LIMNER_OK);
    ASSERT_EQ(limner_set_plane_axis(r, 2, 20.3f / kN), LIMNER_OK);
  };
  auto volume = [](limner_renderer* r) { ASSERT_EQ(limner_set_orbit(r, 30, 20, 1), LIMNER_OK); };
  for (const auto& setup :
       {std::function<void(limner_renderer*)>(slice), std::function<void(limner_renderer*)>(volume)}) {
    const Image a = render_pack(plain, 160, 160, setup), b = render_pack(smooth, 160, 160, setup, &nearest);
    const Image c = render_pack(smooth, 160, 160, setup);
    ASSERT_FALSE(a.rgba.empty());
    EXPECT_EQ(a.rgba, b.rgba);
    EXPECT_NE(a.rgba, c.rgba);  // and the field does change the outlines
  }
}

TEST(Outline, FieldThatDisagreesWithTheMaskIsRefusedNamingTheSection) {
  const auto pack = shapes_pack(true, true);
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(pack.data(), pack.size(), &p), LIMNER_OK);
  gl_context(8, 8);
  // Whichever of the two is uploaded (the field, or the labels with the nearest-objects switch),
  // the other is read beside it and the disagreement found.
  for (const uint32_t flags : {0u, uint32_t(LIMNER_RENDERER_NEAREST_OBJECTS)}) {
    limner_renderer_options options{};
    options.flags = flags;
    limner_renderer* r = nullptr;
    EXPECT_NE(limner_renderer_create(p, &options, &r), LIMNER_OK);
    EXPECT_NE(
        std::string(limner_last_error()).find("BNDY section: voxel 1000 (byte 2000): object 3, but LABL says object 0"),
        std::string::npos)
        << limner_last_error();
    limner_renderer_destroy(r);
  }
  limner_pack_close(p);
}

}  // namespace
}  // namespace limner::test

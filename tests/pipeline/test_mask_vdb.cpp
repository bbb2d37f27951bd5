// The MASK section's per-object level sets (SPEC.md "MASK"): exact round trips on random labels,
// the distances and tiles OpenVDB clients see, and the decoder's refusals.
#include <gtest/gtest.h>
#include <openvdb/io/Stream.h>
#include <openvdb/openvdb.h>

#include <cmath>
#include <cstring>
#include <random>
#include <sstream>

#include "limner/mask_codec.h"

namespace limner {
namespace {

using Dims = std::array<int64_t, 3>;

std::vector<MaskObject> objects_named(std::vector<std::string> names) {
  std::vector<MaskObject> out;
  for (size_t i = 0; i < names.size(); ++i) out.push_back({names[i], uint32_t(10 * (i + 1))});
  return out;
}

size_t at(Dims d, int64_t x, int64_t y, int64_t z) { return size_t((z * d[1] + y) * d[0] + x); }

// Blobs of `count` objects grown from random seeds, plus speckle: 1-voxel objects, shapes touching
// every face of the volume, thin walls and holes.
std::vector<uint16_t> random_labels(Dims d, uint16_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<uint16_t> v(size_t(d[0] * d[1] * d[2]), 0);
  for (int blob = 0; blob < 3 * count; ++blob) {
    const uint16_t o = uint16_t(1 + rng() % count);
    const int64_t cx = rng() % d[0], cy = rng() % d[1], cz = rng() % d[2], r = 1 + rng() % 5;
    for (int64_t z = 0; z < d[2]; ++z)
      for (int64_t y = 0; y < d[1]; ++y)
        for (int64_t x = 0; x < d[0]; ++x)
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) + (z - cz) * (z - cz) <= r * r) v[at(d, x, y, z)] = o;
  }
  for (int s = 0; s < 40; ++s) v[rng() % v.size()] = uint16_t(rng() % (count + 1));
  return v;
}

openvdb::GridPtrVec grids_of(std::span<const std::byte> bytes) {
  openvdb::initialize();
  std::istringstream is(std::string(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  return *openvdb::io::Stream(is).getGrids();
}

std::vector<std::byte> stream_of(const openvdb::GridPtrVec& grids) {
  std::ostringstream os;
  openvdb::io::Stream(os).write(grids);
  const std::string s = os.str();
  std::vector<std::byte> out(s.size());
  std::memcpy(out.data(), s.data(), s.size());
  return out;
}

// A level-set FloatGrid with the given inside voxels, as another writer might make one.
openvdb::FloatGrid::Ptr level_set(const std::string& name, int label, std::vector<openvdb::Coord> inside) {
  openvdb::initialize();
  auto g = openvdb::FloatGrid::create(3.f);
  g->setName(name);
  g->setGridClass(openvdb::GRID_LEVEL_SET);
  if (label >= 0) g->insertMeta("limner_label", openvdb::Int32Metadata(label));
  for (const auto& c : inside) g->tree().setValueOn(c, -0.5f);
  return g;
}

TEST(ObjectMasks, RoundTripIsExactOnRandomLabels) {
  const std::vector<std::pair<Dims, std::array<float, 3>>> cases = {
      {{23, 17, 11}, {1.f, 1.f, 1.f}}, {{19, 9, 14}, {0.7f, 1.1f, 2.5f}}, {{40, 33, 1}, {0.5f, 0.5f, 3.f}}};
  uint32_t seed = 1;
  for (const auto& [d, spacing] : cases) {
    const auto objects = objects_named({"a", "b", "c", "d", "e"});
    const std::vector<uint16_t> labels = random_labels(d, 5, seed++);
    auto bytes = encode_object_masks(d, labels, objects, spacing);
    ASSERT_TRUE(bytes.ok()) << bytes.error().message;
    auto back = decode_object_masks(*bytes, d, objects);
    ASSERT_TRUE(back.ok()) << back.error().message;
    EXPECT_EQ(*back, labels) << "dims " << d[0] << "x" << d[1] << "x" << d[2];
  }
}

TEST(ObjectMasks, OneVoxelObjectsAtTheCornersAndAFullVolume) {
  const Dims d{6, 5, 4};
  std::vector<uint16_t> labels(120, 3);  // object 3 fills everything else, up to every face
  labels[at(d, 0, 0, 0)] = 1;
  labels[at(d, 5, 4, 3)] = 2;
  const auto objects = objects_named({"corner", "far corner", "rest"});
  auto bytes = encode_object_masks(d, labels, objects, {1.f, 2.f, 1.f});
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  EXPECT_EQ(*decode_object_masks(*bytes, d, objects), labels);
  auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(grids_of(*bytes)[2]);
  // Beyond the volume every value is >= 0: the full object ends at the volume's faces.
  for (auto c : {openvdb::Coord(-1, 0, 0), openvdb::Coord(6, 4, 3), openvdb::Coord(2, 2, 4), openvdb::Coord(99, -9, 9)})
    EXPECT_GE(g->tree().getValue(c), 0.f) << c;
}

TEST(ObjectMasks, GridsAreNamedLabelledLevelSetsInWorldUnits) {
  const Dims d{12, 12, 12};
  std::vector<uint16_t> labels(size_t(12 * 12 * 12), 0);
  labels[at(d, 6, 6, 6)] = 1;                                   // one voxel
  for (int64_t x = 0; x < 12; ++x) labels[at(d, x, 1, 1)] = 3;  // a rod; object 2 has no voxels
  labels[at(d, 9, 9, 9)] = 4;
  const auto objects = objects_named({"dot", "empty", "dot", "dot"});
  const std::array<float, 3> spacing{1.f, 1.f, 2.f};
  auto bytes = encode_object_masks(d, labels, objects, spacing);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  const openvdb::GridPtrVec grids = grids_of(*bytes);
  ASSERT_EQ(grids.size(), 3u);  // none for the empty object
  const std::vector<std::string> names{"dot", "dot#2", "dot#3"};
  const std::vector<int> label{10, 30, 40};
  for (size_t i = 0; i < 3; ++i) {
    auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(grids[i]);
    ASSERT_TRUE(g);
    EXPECT_EQ(g->getName(), names[i]);
    EXPECT_EQ(g->getGridClass(), openvdb::GRID_LEVEL_SET);
    EXPECT_EQ(g->metaValue<int32_t>("limner_label"), label[i]);
    EXPECT_EQ(g->transform().voxelSize(), openvdb::Vec3d(1, 1, 2));
    EXPECT_EQ(g->transform().indexToWorld(openvdb::Coord(1, 2, 3)), openvdb::Vec3d(1, 2, 6));
    EXPECT_FLOAT_EQ(g->background(), 6.f);  // 3 voxels of the coarsest axis (2 mm)
  }
  // The single voxel: distance from each voxel centre to its cube, in mm.
  auto dot = openvdb::gridPtrCast<openvdb::FloatGrid>(grids[0]);
  const auto v = [&](int x, int y, int z) { return dot->tree().getValue(openvdb::Coord(6 + x, 6 + y, 6 + z)); };
  EXPECT_FLOAT_EQ(v(0, 0, 0), -0.5f);
  EXPECT_FLOAT_EQ(v(1, 0, 0), 0.5f);
  EXPECT_FLOAT_EQ(v(0, 0, 1), 1.f);  // half a 2 mm voxel
  EXPECT_FLOAT_EQ(v(1, 1, 0), std::sqrt(0.5f));
  EXPECT_FLOAT_EQ(v(3, 0, 0), 2.5f);
  EXPECT_FLOAT_EQ(v(1, 1, 1), std::sqrt(0.25f + 0.25f + 1.f));
  EXPECT_FLOAT_EQ(v(0, 0, 3), 5.f);  // still inside the 6 mm band
  EXPECT_TRUE(dot->tree().isValueOn(openvdb::Coord(6, 6, 9)));
  // The rod's inside is -0.5 everywhere (each voxel is half a voxel from a face), its border at
  // the volume's faces included.
  auto rod = openvdb::gridPtrCast<openvdb::FloatGrid>(grids[1]);
  EXPECT_FLOAT_EQ(rod->tree().getValue(openvdb::Coord(0, 1, 1)), -0.5f);
  EXPECT_FLOAT_EQ(rod->tree().getValue(openvdb::Coord(11, 1, 1)), -0.5f);
  EXPECT_FLOAT_EQ(rod->tree().getValue(openvdb::Coord(5, 3, 1)), 1.5f);
}

TEST(ObjectMasks, DeepInsideIsANegativeTile) {
  const Dims d{40, 40, 40};
  std::vector<uint16_t> labels(size_t(40 * 40 * 40), 0);
  for (int64_t z = 2; z < 38; ++z)
    for (int64_t y = 2; y < 38; ++y)
      for (int64_t x = 2; x < 38; ++x) labels[at(d, x, y, z)] = 1;
  const auto objects = objects_named({"cube"});
  auto bytes = encode_object_masks(d, labels, objects, {1.f, 1.f, 1.f});
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  auto g = openvdb::gridPtrCast<openvdb::FloatGrid>(grids_of(*bytes)[0]);
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(20, 20, 20)), -3.f);
  EXPECT_FALSE(g->tree().isValueOn(openvdb::Coord(20, 20, 20)));
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(4, 20, 20)), -2.5f);  // 3rd voxel in: the band's last
  EXPECT_TRUE(g->tree().isValueOn(openvdb::Coord(4, 20, 20)));
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(5, 20, 20)), -3.f);
  EXPECT_FALSE(g->tree().isValueOn(openvdb::Coord(5, 20, 20)));
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(0, 20, 20)), 1.5f);
  EXPECT_FLOAT_EQ(g->tree().getValue(openvdb::Coord(-1, 20, 20)), 3.f);      // beyond the volume: background
  EXPECT_EQ(g->tree().probeConstLeaf(openvdb::Coord(20, 20, 20)), nullptr);  // the interior is tiles, not leaves
  EXPECT_EQ(g->tree().leafCount(), 125u - 27u);  // the 3^3 leaves (8..31) deep inside became tiles
  EXPECT_EQ(*decode_object_masks(*bytes, d, objects), labels);
}

TEST(ObjectMasks, EncoderRefusesLabelsWithoutObjects) {
  const std::vector<uint16_t> labels{0, 1, 2, 0};
  auto r = encode_object_masks({2, 2, 1}, labels, objects_named({"only"}), {1, 1, 1});
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("object 2 of 1"), std::string::npos) << r.error().message;
  EXPECT_FALSE(encode_object_masks({2, 2, 2}, labels, objects_named({"only"}), {1, 1, 1}).ok());
  const std::vector<uint16_t> fine{0, 1, 1, 0};
  EXPECT_FALSE(encode_object_masks({2, 2, 1}, fine, objects_named({"only"}), {1, 0, 1}).ok());
  EXPECT_FALSE(encode_object_masks({2, 2, 1}, fine, objects_named({"only"}), {1, NAN, 1}).ok());
  EXPECT_TRUE(encode_object_masks({2, 2, 1}, fine, objects_named({"only"}), {1, 1, 1}).ok());
}

void expect_refused(const openvdb::GridPtrVec& grids, Dims d, const std::string& part) {
  const auto objects = objects_named({"a", "b"});  // labels 10 and 20
  auto r = decode_object_masks(stream_of(grids), d, objects);
  ASSERT_FALSE(r.ok()) << "accepted; expected: " << part;
  EXPECT_EQ(r.error().code, Errc::corrupt);
  EXPECT_NE(r.error().message.find(part), std::string::npos) << r.error().message;
}

TEST(ObjectMasks, DecoderRefusesGridsThatBreakTheRules) {
  const Dims d{4, 4, 4};
  const openvdb::Coord c(1, 1, 1);
  expect_refused({level_set("a", -1, {c})}, d, "no int metadata limner_label");
  expect_refused({level_set("a", 7, {c})}, d, "limner_label 7 is no object's label");
  expect_refused({level_set("a", 10, {c}), level_set("a#2", 10, {{2, 2, 2}})}, d, "a second grid for label 10");
  expect_refused({level_set("a", 10, {{4, 1, 1}})}, d, "inside voxel (4, 1, 1) is outside the volume");
  expect_refused({level_set("a", 10, {{-1, 0, 0}})}, d, "outside the volume");
  expect_refused({level_set("a", 10, {c}), level_set("b", 20, {c})}, d, "objects overlap");
  auto positive_outside = level_set("a", 10, {c});
  positive_outside->tree().setValueOn(openvdb::Coord(0, 9, 0), 1.f);
  expect_refused({positive_outside}, d, "active voxel (0, 9, 0) is outside the volume");
  auto fog = level_set("a", 10, {c});
  fog->setGridClass(openvdb::GRID_FOG_VOLUME);
  expect_refused({fog}, d, "not level set");
  auto negative_background = level_set("a", 10, {});
  negative_background->tree().root().setBackground(-1.f, false);
  expect_refused({negative_background}, d, "background");
  auto ints = openvdb::Int32Grid::create(0);
  ints->setName("labels");
  expect_refused({ints}, d, "a Tree_int32_5_4_3 grid, not a FloatGrid (a 1.0/1.1 mask: limner-bake upgrade)");
  // A legacy stream through the new decoder, and garbage.
  auto legacy = encode_label_mask(d, std::vector<int32_t>(64, 10), {1, 1, 1});
  ASSERT_TRUE(legacy.ok());
  EXPECT_FALSE(decode_object_masks(*legacy, d, objects_named({"a"})).ok());
  const std::vector<std::byte> junk(100, std::byte{0x5a});
  auto r = decode_object_masks(junk, d, objects_named({"a"}));
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("MASK"), std::string::npos) << r.error().message;
}

TEST(ObjectMasks, DecoderAcceptsOtherWritersValidGrids) {
  // Grids in any order, a positive active voxel inside the volume, no grid for object a.
  auto b = level_set("whatever", 20, {{0, 0, 0}, {3, 3, 3}});
  b->tree().setValueOn(openvdb::Coord(1, 0, 0), 0.5f);
  auto r = decode_object_masks(stream_of({b}), {4, 4, 4}, objects_named({"a", "b"}));
  ASSERT_TRUE(r.ok()) << r.error().message;
  std::vector<uint16_t> want(64, 0);
  want[0] = want[63] = 2;
  EXPECT_EQ(*r, want);
}

TEST(LegacyLabelMask, RoundTripAndOutOfBoundsRefused) {
  const Dims d{5, 3, 2};
  std::vector<int32_t> labels(30, 0);
  labels[4] = 7, labels[29] = 9;
  auto bytes = encode_label_mask(d, labels, {1, 1, 1});
  ASSERT_TRUE(bytes.ok());
  EXPECT_EQ(*decode_label_mask(*bytes, d), labels);
  auto small = decode_label_mask(*bytes, {5, 3, 1});
  ASSERT_FALSE(small.ok());
  EXPECT_NE(small.error().message.find("active voxel (4, 2, 1) is outside the volume"), std::string::npos)
      << small.error().message;
}

}  // namespace
}  // namespace limner

// The GPU-ready sections (SPEC.md LABL, GRAD, BRCK): exact values on volumes whose answer is known,
// and refusals that name the section and the byte.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "limner/pack_gpu.h"
#include "test_util.h"

namespace limner::test {
namespace {

constexpr uint32_t kX = 10, kY = 6, kZ = 5;

// v = 20 x (0..180), so n(v) = x / 9: the gradient is +x everywhere, 1/9 per voxel inside.
std::vector<uint8_t> ramp_volume() {
  std::vector<uint8_t> v(size_t(kX) * kY * kZ);
  for (uint32_t z = 0; z < kZ; ++z)
    for (uint32_t y = 0; y < kY; ++y)
      for (uint32_t x = 0; x < kX; ++x) v[(size_t(z) * kY + y) * kX + x] = uint8_t(20 * x);
  return v;
}

// Object 1 on x < 5, object 2 on x >= 5.
std::vector<uint8_t> halves() {
  std::vector<uint8_t> l(size_t(kX) * kY * kZ);
  for (size_t i = 0; i < l.size(); ++i) l[i] = (i % kX) < 5 ? 1 : 2;
  return l;
}

// SVOL, two segmented OBJS records and the GPU sections (brick size 4).
std::vector<std::byte> gpu_pack(const std::vector<uint8_t>& volume, const std::vector<uint8_t>& labels) {
  PackWriter w;
  SectionShape vol = shape3(pack::kElemU8, kX, kY, kZ);
  vol.value_range[0] = 0, vol.value_range[1] = 180;
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vol, bytes_of(volume)).ok());
  std::vector<pack::ObjectParams> objects(2);
  for (uint32_t i = 0; i < 2; ++i) {
    std::memset(&objects[i], 0, sizeof objects[i]);
    objects[i].label = i + 1;
    objects[i].flags = pack::kObjectVisible;
    objects[i].render_scale = 1;
  }
  SectionShape objs;
  objs.element_type = pack::kElemStruct, objs.dims[0] = 2;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, objs, bytes_of(objects)).ok());
  SectionShape mask = shape3(pack::kElemBytes, kX, kY, kZ);  // a stand-in: validate does not parse VDB
  const std::vector<uint8_t> fake_vdb(16, 0);
  EXPECT_TRUE(w.add(pack::kKindMask, 0, mask, bytes_of(fake_vdb)).ok());
  const StoredVolume stored{{kX, kY, kZ}, {1, 1, 1}, pack::kElemU8, 0, 180, bytes_of(volume)};
  EXPECT_TRUE(add_gpu_sections(w, stored, labels, pack::kCodecZstd, pack::kGradientsStored, 4).ok());
  return w.finish_memory();
}

TEST(GpuSections, GradientOfARampIsPlusXWithItsMagnitude) {
  const auto bytes = gpu_pack(ramp_volume(), halves());
  auto reader = PackReader::open_memory(bytes);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto g = read_gradients(*reader, {kX, kY, kZ});
  ASSERT_TRUE(g.ok()) << g.error().message;
  for (uint32_t x = 0; x < kX; ++x) {
    const uint8_t* t = &g->texels()[size_t(x + kX * (2 + kY * 2)) * 4];
    EXPECT_EQ(t[0], 255) << "x " << x;  // unit +x: (1 * 0.5 + 0.5) * 255
    EXPECT_EQ(t[1], 128);
    EXPECT_EQ(t[2], 128);
    // Central differences inside, one-sided of width 1 at the faces: 1/9 either way, in 1/255.
    EXPECT_EQ(t[3], uint8_t(std::lround(255.0 / 9))) << "x " << x;
  }
}

TEST(GpuSections, BricksHoldTheRangeAndObjectsOfTheirVoxelsAndTheFilterReach) {
  const auto bytes = gpu_pack(ramp_volume(), halves());
  auto reader = PackReader::open_memory(bytes);
  ASSERT_TRUE(reader.ok());
  auto b = read_bricks(*reader, {kX, kY, kZ}, 2);
  ASSERT_TRUE(b.ok()) << b.error().message;
  EXPECT_EQ(b->brick, 4u);
  EXPECT_EQ(b->dims, (std::array<uint32_t, 3>{3, 2, 2}));
  // Brick x = 0 covers voxels 0..4 (its own 0..3 and 4, the filter's reach): x / 9 for x in 0..4.
  auto norm = [](int x) { return uint16_t(std::lround(x / 9.0 * 65535)); };
  EXPECT_EQ(b->ranges[0].value_min, norm(0));
  EXPECT_EQ(b->ranges[0].value_max, norm(4));
  EXPECT_EQ(b->ranges[1].value_min, norm(3));  // brick x = 1: voxels 3..8
  EXPECT_EQ(b->ranges[1].value_max, norm(8));
  const std::vector<uint8_t> first(b->objects.begin() + b->offsets[0], b->objects.begin() + b->offsets[1]);
  const std::vector<uint8_t> second(b->objects.begin() + b->offsets[1], b->objects.begin() + b->offsets[2]);
  const std::vector<uint8_t> third(b->objects.begin() + b->offsets[2], b->objects.begin() + b->offsets[3]);
  EXPECT_EQ(first, (std::vector<uint8_t>{1}));      // voxels 0..4: object 1 only
  EXPECT_EQ(second, (std::vector<uint8_t>{1, 2}));  // voxels 3..8 cross x = 5
  EXPECT_EQ(third, (std::vector<uint8_t>{2}));      // voxels 7..9
  EXPECT_TRUE(reader->validate().ok()) << reader->validate().error().message;
}

// Rewrites one section's payload in place and reseals every checksum, so only the section's own
// rules can catch it.
std::vector<std::byte> patched(std::vector<std::byte> bytes, uint32_t kind, size_t at, std::byte value) {
  auto reader = PackReader::open_memory(bytes);
  EXPECT_TRUE(reader.ok());
  const pack::SectionEntry* e = reader->find(kind);
  EXPECT_TRUE(e && e->codec == pack::kCodecNone);
  bytes[size_t(e->offset) + at] = value;
  EXPECT_TRUE(reseal(bytes, Reseal::everything));
  return bytes;
}

TEST(GpuSections, ValidateRecomputesGradAndRefusesAByteOffByTwo) {
  auto bytes = gpu_pack(ramp_volume(), halves());
  auto reader = PackReader::open_memory(bytes);
  const auto g = reader->read(*reader->find(pack::kKindGradients));
  const std::byte old = g->bytes()[7];
  bytes = patched(bytes, pack::kKindGradients, 7, std::byte(uint8_t(old) - 2));
  auto bad = PackReader::open_memory(bytes);
  ASSERT_TRUE(bad.ok());
  const Status st = bad->validate();
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().message.find("GRAD section: byte 7"), std::string::npos) << st.error().message;
}

TEST(GpuSections, ShapesThatDisagreeWithTheVolumeAreRefusedNamingTheSection) {
  const auto bytes = gpu_pack(ramp_volume(), halves());
  auto reader = PackReader::open_memory(bytes);
  ASSERT_TRUE(reader.ok());
  auto labels = read_labels(*reader, {kX, kY, kZ + 1}, 2);
  ASSERT_FALSE(labels.ok());
  EXPECT_NE(labels.error().message.find("LABL section: dims 10x6x5 differ from the SVOL dims 10x6x6"),
            std::string::npos)
      << labels.error().message;
  auto grad = read_gradients(*reader, {kX + 1, kY, kZ});
  ASSERT_FALSE(grad.ok());
  EXPECT_NE(grad.error().message.find("GRAD section"), std::string::npos);
  auto bricks = read_bricks(*reader, {kX + 4, kY, kZ}, 2);  // a volume with another brick grid
  ASSERT_FALSE(bricks.ok());
  EXPECT_NE(bricks.error().message.find("BRCK section: needs element type bytes, rank 3 and dims 4x2x2"),
            std::string::npos)
      << bricks.error().message;
  auto few = read_labels(*reader, {kX, kY, kZ}, 1);  // one object only: byte 5 names object 2
  ASSERT_FALSE(few.ok());
  EXPECT_NE(few.error().message.find("byte 5 names object 2 of 1"), std::string::npos) << few.error().message;
}

TEST(GpuSections, BrickPayloadFaultsNameTheByte) {
  BrickGrid g;
  g.brick = 4, g.dims = {2, 1, 1};
  g.ranges = {{0, 10}, {5, 9}};
  g.offsets = {0, 1, 3};
  g.objects = {1, 1, 2};
  const auto good = encode_bricks(g);
  EXPECT_TRUE(decode_bricks(good, g.dims, 4, 3, 2).ok());
  auto bad_objects = good;
  bad_objects[8 + 12 + 2] = std::byte{1};  // brick 1: {1, 1}, not strictly ascending
  auto r = decode_bricks(bad_objects, g.dims, 4, 3, 2);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("object entry 2 (byte 22)"), std::string::npos) << r.error().message;
  auto bad_range = good;
  bad_range[0] = std::byte{20};  // brick 0: min 20 > max 10
  r = decode_bricks(bad_range, g.dims, 4, 3, 2);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("brick 0 (byte 0): min > max"), std::string::npos) << r.error().message;
  auto bad_offsets = good;
  bad_offsets[8 + 4] = std::byte{4};  // offset 1 = 4: past the 3 entries
  r = decode_bricks(bad_offsets, g.dims, 4, 3, 2);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("offset 1 (byte 12) decreases or passes the end"), std::string::npos)
      << r.error().message;
  EXPECT_FALSE(decode_bricks(std::span(good).first(good.size() - 1), g.dims, 4, 3, 2).ok());  // short
}

}  // namespace
}  // namespace limner::test

// The section views (pack_views.h): the OBJS record stride of a newer minor, the object limit,
// the tiling's face check, the atlas's ranges and unused texels, and the exit-code table.
#include <cstring>

#include "limner/exit_codes.h"
#include "limner/pack_views.h"
#include "test_util.h"

namespace limner {
namespace {

using test::bytes_of;

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

pack::ObjectParams object(uint32_t label, const char* name) {
  pack::ObjectParams o{};
  o.label = label;
  o.flags = pack::kObjectVisible;
  std::strncpy(o.name, name, sizeof o.name - 1);
  o.render_scale = 2, o.ambient = 0.25f, o.diffuse = 0.75f, o.opacity = 0.5f;
  o.opacity_tf = label % 2;
  return o;
}

// `count` records of `record` bytes; bytes past 160 are 0xA5 (a newer minor's fields).
std::vector<std::byte> objs_payload(uint32_t count, uint32_t record) {
  std::vector<std::byte> out(size_t(count) * record, std::byte{0xA5});
  for (uint32_t i = 0; i < count; ++i) {
    const pack::ObjectParams o = object(i + 1, i == 0 ? "skull" : "brain");
    std::memcpy(out.data() + size_t(i) * record, &o, sizeof o);
  }
  return out;
}

// A pack holding OBJS (count x record bytes), written as version 1.`minor`.
std::vector<std::byte> objects_pack(uint32_t count, uint32_t record, uint16_t minor = pack::kVersionMinor) {
  PackWriter w;
  SectionShape s;
  s.element_type = pack::kElemStruct, s.dims[0] = count;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, s, objs_payload(count, record)).ok());
  auto b = w.finish_memory();
  auto h = test::header_of(b);
  h.version_minor = minor;
  test::set_header(b, h);
  test::reseal(b);
  return b;
}

TEST(ObjectTable, ANewerMinorsLongerRecordsAreReadByTheirFirst160Bytes) {
  const auto b = objects_pack(2, 192, 1);  // a 1.1 pack with 192-byte records (SPEC.md OBJS)
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->version_minor(), 1);
  auto table = read_objects(*r);
  ASSERT_TRUE(table.ok()) << table.error().message;
  EXPECT_EQ(table->count(), 2u);
  EXPECT_EQ(table->record_size(), 192u);
  const pack::ObjectParams second = (*table)[1];
  EXPECT_EQ(second.label, 2u);
  EXPECT_STREQ(second.name, "brain");
  EXPECT_EQ(second.render_scale, 2.0f);
  EXPECT_EQ(second.opacity, 0.5f);
  EXPECT_EQ(second.opacity_tf, 0u);
  EXPECT_EQ(std::memcmp(second.reserved, std::vector<uint8_t>(40, 0).data(), 40), 0)
      << "the record's own bytes, not the next";
  EXPECT_TRUE(r->validate().ok()) << r->validate().error().message;
}

TEST(ObjectTable, MoreObjectsThanAPackHoldsAreRefusedNamingTheLimit) {
  const auto fits = objects_pack(pack::kMaxObjects, 160);  // kept alive: the reader views these bytes
  auto ok = PackReader::open_memory(fits);
  ASSERT_TRUE(ok.ok());
  EXPECT_TRUE(read_objects(*ok).ok());
  const auto b = objects_pack(pack::kMaxObjects + 1, 160);
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok()) << "opening checks shapes, the view checks the count";
  auto table = read_objects(*r);
  ASSERT_FALSE(table.ok());
  EXPECT_EQ(table.error().code, Errc::corrupt);
  EXPECT_TRUE(contains(table.error().message, "OBJS section")) << table.error().message;
  EXPECT_TRUE(contains(table.error().message, "256 objects, more than the 255")) << table.error().message;
  Status v = r->validate();
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(contains(v.error().message, "256 objects")) << v.error().message;
}

TEST(ObjectTable, DuplicateAndBackgroundLabelsAndNonFiniteFieldsAreRefused) {
  auto payload = objs_payload(2, 160);
  pack::ObjectParams o;
  std::memcpy(&o, payload.data() + 160, sizeof o);
  o.label = 1;  // object 0's
  std::memcpy(payload.data() + 160, &o, sizeof o);
  PackWriter w;
  SectionShape s;
  s.element_type = pack::kElemStruct, s.dims[0] = 2;
  ASSERT_TRUE(w.add(pack::kKindObjects, 0, s, payload).ok());
  const auto b = w.finish_memory();
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  auto t = read_objects(*r);
  ASSERT_FALSE(t.ok());
  EXPECT_TRUE(contains(t.error().message, "object 1 (payload byte 160)")) << t.error().message;
  EXPECT_TRUE(contains(t.error().message, "label 1 is also object 0's")) << t.error().message;

  o.label = 0;
  std::memcpy(payload.data() + 160, &o, sizeof o);
  PackWriter w2;
  ASSERT_TRUE(w2.add(pack::kKindObjects, 0, s, payload).ok());
  const auto b2 = w2.finish_memory();
  auto r2 = PackReader::open_memory(b2);
  EXPECT_TRUE(contains(read_objects(*r2).error().message, "label (record byte 0) is 0"))
      << read_objects(*r2).error().message;

  o.label = 7, o.diffuse = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(payload.data() + 160, &o, sizeof o);
  PackWriter w3;
  ASSERT_TRUE(w3.add(pack::kKindObjects, 0, s, payload).ok());
  const auto b3 = w3.finish_memory();
  auto r3 = PackReader::open_memory(b3);
  EXPECT_TRUE(contains(read_objects(*r3).error().message, "diffuse is not finite"))
      << read_objects(*r3).error().message;
}

// A 2 x 2 x 1 tiling of k = 2 (16 cubes).
std::vector<std::byte> tiling_pack(std::vector<uint8_t> cells) {
  PackWriter w;
  SectionShape ts = test::shape3(pack::kElemU8, 2, 2, 1);
  ts.params[pack::kTilingColours] = 2;
  EXPECT_TRUE(w.add(pack::kKindTiling, 0, ts, bytes_of(cells)).ok());
  return w.finish_memory();
}

TEST(Tiling, NeighbouringFacesMustMatch) {
  const auto good = tiling_pack({0, 1, 2, 4});
  auto r = PackReader::open_memory(good);
  ASSERT_TRUE(r.ok());
  auto t = read_tiling(*r);
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->cube(1, 1, 0), 4u);
  // Cube 3 at (1, 1): its -x face has colour 1, but cube 2 beside it has +x colour 0.
  const auto bad = tiling_pack({0, 1, 2, 3});
  auto rb = PackReader::open_memory(bad);
  ASSERT_TRUE(rb.ok());
  auto tb = read_tiling(*rb);
  ASSERT_FALSE(tb.ok());
  EXPECT_EQ(tb.error().code, Errc::corrupt);
  EXPECT_TRUE(contains(tb.error().message, "TILE section")) << tb.error().message;
  EXPECT_TRUE(contains(tb.error().message,
                       "cell (1, 1, 0) (cube 3): its -x face has colour 1 but the neighbour's +x face has 0"))
      << tb.error().message;
  EXPECT_FALSE(rb->validate().ok());
}

// One set (k = 2, S = 4) of cubes of size `cube` with gutter 0; every cube texel opaque.
struct AtlasPack {
  std::vector<uint8_t> texels = std::vector<uint8_t>(16 * 16 * 4 * 4, 0);
  uint32_t slot = 4, cube = 3;
  std::vector<std::byte> bytes() const {
    PackWriter w;
    SectionShape a = test::shape3(pack::kElemU8, 4 * slot, 4 * slot, slot, 4);
    a.params[pack::kAtlasSlotSize] = slot, a.params[pack::kAtlasSetCount] = 1;
    a.params[pack::kAtlasColours] = 2, a.params[pack::kAtlasLayersPerSet] = 1;
    EXPECT_TRUE(w.add(pack::kKindAtlas, 0, a, bytes_of(texels)).ok());
    pack::ObjectParams o = object(1, "bone");
    o.flags |= pack::kObjectHasCubes, o.cube_size = cube, o.atlas_set = 0;
    SectionShape s;
    s.element_type = pack::kElemStruct, s.dims[0] = 1;
    EXPECT_TRUE(w.add(pack::kKindObjects, 0, s, std::as_bytes(std::span(&o, 1))).ok());
    return w.finish_memory();
  }
};

AtlasPack filled_atlas() {
  AtlasPack p;
  for (uint32_t cube = 0; cube < 16; ++cube)
    for (uint32_t z = 0; z < p.cube; ++z)
      for (uint32_t y = 0; y < p.cube; ++y)
        for (uint32_t x = 0; x < p.cube; ++x) {
          const pack::AtlasSlot s = pack::atlas_slot(0, cube, p.slot, 1);
          uint8_t* t = &p.texels[(((s.z + z) * 16 + s.y + y) * 16 + s.x + x) * 4];
          t[0] = uint8_t(cube * 10), t[1] = uint8_t(x + 1), t[3] = 255;
        }
  return p;
}

TEST(Atlas, UnusedTexelsAreZeroAndTheCubesOpaque) {
  AtlasPack p = filled_atlas();
  const auto good = p.bytes();
  auto r = PackReader::open_memory(good);
  ASSERT_TRUE(r.ok());
  EXPECT_TRUE(r->validate().ok()) << r->validate().error().message;
  auto a = read_atlas(*r);
  ASSERT_TRUE(a.ok()) << a.error().message;
  EXPECT_EQ(a->slot_size, 4u);
  EXPECT_EQ(a->texels()[a->texel_index(1, 0, 0) * 4 + 1], 2);

  p.texels[(3 * 16 * 16 + 0) * 4 + 0] = 9;  // texel (0, 0, 3): beyond cube 0's 3 texels
  const auto bad = p.bytes();
  auto rb = PackReader::open_memory(bad);
  ASSERT_TRUE(rb.ok());
  Status v = rb->validate();
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(contains(v.error().message, "ATLS section")) << v.error().message;
  EXPECT_TRUE(contains(v.error().message, "set 0 cube 0: texel (0, 0, 3)")) << v.error().message;
  EXPECT_TRUE(contains(v.error().message, "is not (0, 0, 0, 0)")) << v.error().message;
}

TEST(Atlas, AnObjectsCubeMustFitItsSlot) {
  AtlasPack p = filled_atlas();
  p.cube = 5;  // > S = 4
  const auto b = p.bytes();
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  auto objects = read_objects(*r);
  ASSERT_TRUE(objects.ok());
  auto a = read_atlas(*r, &*objects);
  ASSERT_FALSE(a.ok());
  EXPECT_TRUE(contains(a.error().message, "cube_size 5 exceeds the slot size 4")) << a.error().message;
}

TEST(Volume, DimsSpacingAndValuesAsStored) {
  const auto b = test::small_pack();
  auto r = PackReader::open_memory(b);
  ASSERT_TRUE(r.ok());
  auto v = read_volume(*r);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->dims, (std::array<uint32_t, 3>{4, 3, 2}));
  EXPECT_EQ(v->voxel_count(), 24u);
  EXPECT_EQ(v->values<uint8_t>()[5], 15);
  EXPECT_TRUE(v->data.is_view()) << "codec none is used in place";
  EXPECT_TRUE(check_volume_values(*v).ok());
  EXPECT_EQ(read_opacity(*r).error().code, Errc::not_found);
}

// The one table both tools use (README.md "Exit codes").
static_assert(exit_code(Errc::ok) == 0);
static_assert(exit_code(Errc::bad_input) == 1 && exit_code(Errc::not_found) == 1);
static_assert(exit_code(Errc::invalid_argument) == 2);
static_assert(exit_code(Errc::io_error) == 3);
static_assert(exit_code(Errc::not_a_pack) == 4 && exit_code(Errc::truncated) == 4 && exit_code(Errc::corrupt) == 4 &&
              exit_code(Errc::checksum_mismatch) == 4);
static_assert(exit_code(Errc::unsupported_version) == 5 && exit_code(Errc::unsupported_feature) == 5);
static_assert(exit_code(Errc::out_of_memory) == 6);
static_assert(exit_code(Errc::gl_error) == 7);
static_assert(exit_code(Errc::cancelled) == 130);

}  // namespace
}  // namespace limner

// BNDY, the boundary field: round trip, validation, and refusal of damaged payloads by name.
#include <cstring>

#include "limner/boundary_lookup.h"
#include "test_util.h"

namespace limner {
namespace {

// 4 x 3 x 2 voxels: object 1 in x < 2, object 2 elsewhere; the mixed flag where the cell to +1
// holds both (x == 1).
std::vector<pack::BoundaryTexel> field() {
  std::vector<pack::BoundaryTexel> t(24);
  for (uint32_t i = 0; i < 24; ++i) {
    const uint32_t x = i % 4;
    t[i] = {uint8_t(x < 2 ? 1 : 2), uint8_t((x == 1 ? pack::kBoundaryMixed : 0) | (x == 0 || x == 3 ? 100 : 20))};
  }
  return t;
}

std::vector<std::byte> pack_with(const std::vector<pack::BoundaryTexel>& texels, float top = 2) {
  PackWriter w;
  SectionShape vol = test::shape3(pack::kElemU8, 4, 3, 2);
  vol.value_range[1] = 255;
  const std::vector<uint8_t> volume(24, 7);
  EXPECT_TRUE(w.add(pack::kKindVolume, 0, vol, test::bytes_of(volume)).ok());
  SectionShape mask = test::shape3(pack::kElemBytes, 4, 3, 2);
  const std::vector<uint8_t> vdb(16, 0);  // MASK payloads are not parsed by the format library
  EXPECT_TRUE(w.add(pack::kKindMask, 0, mask, test::bytes_of(vdb)).ok());
  std::vector<pack::ObjectParams> objects(2);
  std::memset(objects.data(), 0, sizeof(pack::ObjectParams) * 2);
  objects[0].label = 1, objects[1].label = 2;
  SectionShape objs;
  objs.element_type = pack::kElemStruct, objs.dims[0] = 2;
  EXPECT_TRUE(w.add(pack::kKindObjects, 0, objs, test::bytes_of(objects)).ok());
  SectionShape b = test::shape3(pack::kElemU8, 4, 3, 2, 2);
  b.value_range[1] = top;
  EXPECT_TRUE(w.add(pack::kKindBoundary, 0, b, test::bytes_of(texels), pack::kCodecZstd).ok());
  return w.finish_memory();
}

std::string validate(const std::vector<std::byte>& bytes) {
  auto r = PackReader::open_memory(bytes);
  if (!r) return r.error().message;
  Status s = r->validate();
  return s ? "" : s.error().message;
}

TEST(Boundary, RoundTripsAndValidates) {
  const auto texels = field();
  const auto bytes = pack_with(texels);
  auto r = PackReader::open_memory(bytes);
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(validate(bytes), "");
  const auto* e = r->find(pack::kKindBoundary);
  ASSERT_NE(e, nullptr);
  auto data = r->read(*e, true);
  ASSERT_TRUE(data.ok());
  ASSERT_EQ(data->size(), texels.size() * 2);
  EXPECT_EQ(std::memcmp(data->data(), texels.data(), data->size()), 0);
  // The lookup: each voxel centre keeps its object; between x = 1 (margin 20) and x = 2 (margin
  // 20) the outline is the face x = 2.
  const uint32_t d[3] = {4, 3, 2};
  const float at_centre[3] = {1.5f, 1.5f, 0.5f}, left[3] = {1.95f, 1.5f, 0.5f}, right[3] = {2.05f, 1.5f, 0.5f};
  const auto* t = reinterpret_cast<const pack::BoundaryTexel*>(data->data());
  EXPECT_EQ(pack::boundary_object_at(t, d, at_centre), 1);
  EXPECT_EQ(pack::boundary_object_at(t, d, left), 1);
  EXPECT_EQ(pack::boundary_object_at(t, d, right), 2);
}

TEST(Boundary, DamagedFieldsAreRefusedNamingTheSection) {
  auto zero_margin = field();
  zero_margin[5].margin_mixed = pack::kBoundaryMixed;
  EXPECT_NE(validate(pack_with(zero_margin)).find("BNDY"), std::string::npos);
  EXPECT_NE(validate(pack_with(zero_margin)).find("margin is 0"), std::string::npos);
  auto wrong_flag = field();
  wrong_flag[4].margin_mixed = 100;  // x == 0 next to x == 1: same object, so no flag; set it on x == 1's...
  wrong_flag[5].margin_mixed = 20;   // ...and clear it at x == 1, whose cell holds both objects
  EXPECT_NE(validate(pack_with(wrong_flag)).find("mixed flag"), std::string::npos);
  auto unknown = field();
  unknown[0] = {3, uint8_t(pack::kBoundaryMixed | 100)};  // its cell now holds objects 3 and 1
  EXPECT_NE(validate(pack_with(unknown, 3)).find("BNDY names object 3 but OBJS holds 2"), std::string::npos);
  EXPECT_NE(validate(pack_with(unknown, 2)).find("exceeds value_range"), std::string::npos);
}

}  // namespace
}  // namespace limner

// The format owns the contract, runtime side: the C API and the renderer read OBJS
// through the format's ObjectTable. A 1.1 pack whose OBJS records are longer than 160 bytes
// (SPEC.md OBJS: readers read the first 160) opens with the right objects and renders; a pack
// with more than pack::kMaxObjects objects is refused with a message naming both numbers.
// NOTE for the 1.2 load path: the fixture has no GRAD/BRCK; if the runtime comes to refuse packs
// without them, the fixture (fixture.cpp) must write them for these tests to keep their meaning.
#include <cstring>
#include <string>

#include "fixture.h"
#include "gl_env.h"

namespace limner::test {
namespace {

TEST(ObjectTable, LongerRecordsOfANewerMinorAreReadByTheirFirst160Bytes) {
  FixtureOptions o;
  o.object_record_size = 192;
  o.version_minor = 1;
  const Fixture f = make_fixture(o);
  limner_pack* p = nullptr;
  ASSERT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_OK) << limner_last_error();
  EXPECT_EQ(limner_pack_object_count(p), 2u);
  for (uint32_t i = 0; i < 2; ++i) {
    limner_object_info info{};
    ASSERT_EQ(limner_pack_object_info(p, i, &info), LIMNER_OK);
    EXPECT_STREQ(info.name, f.objects[i].name);
    EXPECT_EQ(info.label, f.objects[i].label);
  }
  EXPECT_EQ(limner_pack_find_object(p, "green"), 1);
  limner_pack_close(p);
  // The renderer takes the same objects: the render equals that of the 160-byte fixture.
  const Image longer = render_pack(f.pack, 48, 48, front_view);
  const Image plain = render_pack(make_fixture().pack, 48, 48, front_view);
  ASSERT_EQ(longer.rgba.size(), plain.rgba.size());
  EXPECT_EQ(longer.rgba, plain.rgba);
  size_t lit = 0;
  for (size_t i = 0; i < plain.rgba.size(); i += 4) lit += plain.rgba[i] + plain.rgba[i + 1] > 64;
  EXPECT_GT(lit, 100u) << "the fixture shows its objects";
}

TEST(ObjectTable, MoreObjectsThanAPackHoldsAreRefusedWithTheLimit) {
  FixtureOptions o;
  o.object_count = pack::kMaxObjects + 1;
  const Fixture f = make_fixture(o);
  limner_pack* p = nullptr;
  EXPECT_EQ(limner_pack_open_memory(f.pack.data(), f.pack.size(), &p), LIMNER_ERROR_CORRUPT);
  const std::string message = limner_last_error();
  EXPECT_NE(message.find("OBJS"), std::string::npos) << message;
  EXPECT_NE(message.find("256 objects, more than the 255"), std::string::npos) << message;
  EXPECT_EQ(p, nullptr);
}

}  // namespace
}  // namespace limner::test

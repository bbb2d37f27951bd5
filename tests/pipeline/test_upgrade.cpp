// limner-bake upgrade: a 1.0 pack becomes a valid 1.2 pack whose other sections are byte-identical,
// and every refusal is one line, a non-zero exit and no output.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <sstream>

#include "limner/pack.h"
#include "limner/pack_gpu.h"
#include "limner/pack_views.h"
#include "limner/pipeline.h"

namespace limner {
namespace {

namespace fs = std::filesystem;
const std::string kGolden = std::string(LIMNER_SOURCE_DIR) + "/tests/golden/golden_v1_0.limner";

std::vector<std::byte> read_all(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::string s((std::istreambuf_iterator<char>(f)), {});
  std::vector<std::byte> out(s.size());
  std::memcpy(out.data(), s.data(), s.size());
  return out;
}

TEST(Upgrade, KeepsEverySectionButMaskAndVolumeByteForByteAndAddsTheGpuSections) {
  auto old = PackReader::open(kGolden);
  ASSERT_TRUE(old.ok()) << old.error().message;
  ASSERT_TRUE(old->find(pack::kKindMask));
  auto bytes = upgrade_pack_memory(*old, pack::kCodecZstd);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  auto now = PackReader::open_memory(*bytes);
  ASSERT_TRUE(now.ok()) << now.error().message;
  EXPECT_TRUE(now->validate().ok());
  EXPECT_EQ(now->version_major(), 1);
  EXPECT_EQ(now->version_minor(), pack::kVersionMinor);
  for (const auto& e : old->sections()) {
    if (e.kind == pack::kKindMask || e.kind == pack::kKindVolume) continue;  // rewritten; SVOL's values below
    const pack::SectionEntry* n = now->find(e.kind, e.id);
    ASSERT_TRUE(n) << fourcc_string(e.kind);
    pack::SectionEntry a = e, b = *n;
    a.offset = b.offset = 0;
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << fourcc_string(e.kind) << " entry changed";
    auto sa = old->stored_view(e);
    auto sb = now->stored_view(*n);
    ASSERT_TRUE(sa.ok() && sb.ok());
    EXPECT_TRUE(std::equal(sa->begin(), sa->end(), sb->begin(), sb->end()))
        << fourcc_string(e.kind) << " bytes changed";
  }
  // SVOL holds the same values, stored as the bake stores them now (compressed).
  const auto* svol = now->find(pack::kKindVolume);
  {
    auto a = read_volume(*old), b = read_volume(*now);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->element_type, pack::kElemU8);
    ASSERT_EQ(b->element_type, pack::kElemU8);
    EXPECT_EQ(b->value_offset, a->value_offset);
    EXPECT_TRUE(std::ranges::equal(a->values<uint8_t>(), b->values<uint8_t>()));
    EXPECT_EQ(svol->codec, pack::kCodecZstd);
  }
  // LABL holds the old mask's objects: every voxel the old Int32Grid labels, as OBJS index + 1.
  const std::array<uint32_t, 3> dims{svol->dims[0], svol->dims[1], svol->dims[2]};
  auto objs = now->read(*now->find(pack::kKindObjects));
  ASSERT_TRUE(objs.ok());
  const auto* objs_entry = now->find(pack::kKindObjects);
  std::map<int32_t, uint8_t> object_of_label;
  for (uint32_t i = 0; i < objs_entry->dims[0]; ++i) {
    pack::ObjectParams o;
    std::memcpy(&o, objs->bytes().data() + i * (objs->size() / objs_entry->dims[0]), sizeof o);
    if (!(o.flags & pack::kObjectByValueRange)) object_of_label[int32_t(o.label)] = uint8_t(i + 1);
  }
  auto old_mask = old->read(*old->find(pack::kKindMask));
  ASSERT_TRUE(old_mask.ok());
  auto old_labels = decode_label_mask(old_mask->bytes(), {dims[0], dims[1], dims[2]});
  ASSERT_TRUE(old_labels.ok()) << old_labels.error().message;
  auto labels = read_labels(*now, dims, objs_entry->dims[0]);
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  size_t labelled = 0;
  for (size_t i = 0; i < old_labels->size(); ++i) {
    const auto it = object_of_label.find((*old_labels)[i]);
    const uint8_t want = it == object_of_label.end() ? 0 : it->second;
    ASSERT_EQ(labels->texels()[i], want) << "voxel " << i;
    labelled += want != 0;
  }
  EXPECT_GT(labelled, 0u);
  EXPECT_EQ(now->find(pack::kKindGradients), nullptr) << "the player derives GRAD, as from a bake";
  EXPECT_TRUE(read_volume(*now)->gradients_derived);
  EXPECT_TRUE(read_bricks(*now, dims, objs_entry->dims[0]).ok());
}

class UpgradeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_upgrade_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path path(const std::string& name) const { return dir_ / name; }
  // Runs limner-bake upgrade; returns the exit code and keeps stderr in err_.
  int upgrade(const fs::path& in, const fs::path& out, const std::string& extra = "") {
    const std::string cmd = std::string(LIMNER_BAKE) + " upgrade " + in.string() + " " + out.string() + " " + extra +
                            " >/dev/null 2>" + path("err.txt").string();
    const int rc = std::system(cmd.c_str());
    std::ifstream f(path("err.txt"));
    err_.assign((std::istreambuf_iterator<char>(f)), {});
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
  }
  void expect_one_line_refusal(int rc, const std::string& needle) {
    EXPECT_NE(rc, 0);
    EXPECT_LT(rc, 100);
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_NE(err_.find(needle), std::string::npos) << err_;
  }
  fs::path dir_;
  std::string err_;
};

// A 1.2 pack from before SVOL kept integers: f32 Hounsfield units, uncompressed, with GRAD stored.
// Upgraded, SVOL is rewritten (u16 with an offset, zstd, gradients derived), the values stay, GRAD
// is dropped, BRCK (made from the same normalised values) passes validation unchanged; upgrading
// again has nothing to do.
TEST(Upgrade, StoresAnOlderFloatScanAsItsIntegers) {
  const std::array<uint32_t, 3> dims{12, 10, 8};
  std::vector<float> hu(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  for (size_t i = 0; i < hu.size(); ++i) hu[i] = float(int(i * 37 % 2000) - 1000);
  PackWriter w;
  SectionShape s;
  s.element_type = pack::kElemF32, s.rank = 3;
  for (int a = 0; a < 3; ++a) s.dims[a] = dims[size_t(a)], s.spacing[a] = 1;
  s.value_range[0] = -1000, s.value_range[1] = 999;
  const auto bytes = std::as_bytes(std::span(hu));
  ASSERT_TRUE(w.add(pack::kKindVolume, 0, s, bytes).ok());
  ASSERT_TRUE(add_gpu_sections(w, StoredVolume{dims, {1, 1, 1}, pack::kElemF32, -1000, 999, bytes}, {},
                               pack::kCodecZstd, pack::kGradientsStored)
                  .ok());
  const auto old_bytes = w.finish_memory();
  auto old = PackReader::open_memory(old_bytes);
  ASSERT_TRUE(old.ok()) << old.error().message;
  auto up = upgrade_pack_memory(*old, pack::kCodecZstd);
  ASSERT_TRUE(up.ok()) << up.error().message;
  auto now = PackReader::open_memory(*up);
  ASSERT_TRUE(now.ok()) << now.error().message;
  EXPECT_TRUE(now->validate().ok());
  auto v = read_volume(*now);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->element_type, pack::kElemU16);
  EXPECT_EQ(v->value_offset, -1000);
  EXPECT_EQ(now->find(pack::kKindVolume)->codec, pack::kCodecZstd);
  const auto stored = v->values<uint16_t>();
  for (size_t i = 0; i < hu.size(); ++i) ASSERT_EQ(float(stored[i] + v->value_offset), hu[i]) << "voxel " << i;
  EXPECT_TRUE(v->gradients_derived);
  EXPECT_EQ(now->find(pack::kKindGradients), nullptr);
  EXPECT_EQ(now->find(pack::kKindBricks)->checksum, old->find(pack::kKindBricks)->checksum);
  auto again = upgrade_pack_memory(*now, pack::kCodecZstd);
  ASSERT_FALSE(again.ok());
  EXPECT_NE(again.error().message.find("nothing to upgrade"), std::string::npos) << again.error().message;
}

TEST_F(UpgradeCli, UpgradesAndRefusesAPackThatIsAlreadyNew) {
  ASSERT_EQ(upgrade(kGolden, path("new.limner")), 0) << err_;
  auto reader = PackReader::open(path("new.limner").string());
  ASSERT_TRUE(reader.ok());
  EXPECT_TRUE(reader->validate().ok());
  expect_one_line_refusal(upgrade(path("new.limner"), path("newer.limner")), "nothing to upgrade");
  EXPECT_FALSE(fs::exists(path("newer.limner")));
}

TEST_F(UpgradeCli, RefusesAnExistingOutputWithoutForceAndLeavesItAlone) {
  { std::ofstream(path("out.limner")) << "keep me"; }
  expect_one_line_refusal(upgrade(kGolden, path("out.limner")), "--force");
  EXPECT_EQ(read_all(path("out.limner")).size(), 7u);
  EXPECT_EQ(upgrade(kGolden, path("out.limner"), "--force"), 0) << err_;
  EXPECT_TRUE(PackReader::open(path("out.limner").string()).ok());
}

TEST_F(UpgradeCli, RefusesADamagedPackWithoutWritingAnything) {
  std::vector<std::byte> bytes = read_all(kGolden);
  auto reader = PackReader::open_memory(bytes);
  ASSERT_TRUE(reader.ok());
  const auto* svol = reader->find(pack::kKindVolume);
  bytes[size_t(svol->offset) + 3] ^= std::byte{0x40};  // a payload byte: only the checksum sees it
  {
    std::ofstream(path("bad.limner"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  expect_one_line_refusal(upgrade(path("bad.limner"), path("out.limner")), "checksum");
  EXPECT_FALSE(fs::exists(path("out.limner")));
  bytes.resize(bytes.size() / 2);  // truncated
  {
    std::ofstream(path("short.limner"), std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  }
  expect_one_line_refusal(upgrade(path("short.limner"), path("out.limner")), "short.limner");
  EXPECT_FALSE(fs::exists(path("out.limner")));
  for (const auto& entry : fs::directory_iterator(dir_))  // no temporary file left behind either
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
}

}  // namespace
}  // namespace limner

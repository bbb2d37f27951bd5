// Safe saves (limner/pack_rewrite.h): unchanged sections byte for byte, validation before the
// rename, a pack changed since it was opened is refused, every refusal leaves the file as it was.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "fixture.h"
#include "limner/pack_rewrite.h"
#include "limner/view_section.h"

namespace limner {
namespace {

std::vector<std::byte> read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::vector<char> c((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::byte> b(c.size());
  std::memcpy(b.data(), c.data(), c.size());
  return b;
}

views::NamedView named(const std::string& name) {
  views::NamedView v;
  v.name = name;
  return v;
}

class PackRewrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("limner_rewrite_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "p.limner").string();
    test::write_file(path_, test::make_fixture().pack);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  SectionChange views_change(const std::string& name) {
    views::ViewSet set;
    set.views.push_back(named(name));
    const std::string json = views::to_json(set);
    SectionChange c;
    c.kind = pack::kKindViews;
    c.bytes.resize(json.size());
    std::memcpy(c.bytes.data(), json.data(), json.size());
    return c;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(PackRewrite, UnchangedSectionsAreCopiedByteForByte) {
  const auto before = read_all(path_);
  auto old_reader = PackReader::open_memory(before);
  ASSERT_TRUE(old_reader.ok());
  auto fp = fingerprint_pack(path_);
  auto reader = PackReader::open(path_);
  ASSERT_TRUE(fp.ok() && reader.ok());
  const SectionChange c = views_change("first");
  ASSERT_TRUE(rewrite_pack(*reader, *fp, std::span(&c, 1)).ok());

  const auto after = read_all(path_);
  auto fresh = PackReader::open_memory(after);
  ASSERT_TRUE(fresh.ok());
  EXPECT_TRUE(fresh->validate().ok());
  ASSERT_EQ(fresh->sections().size(), old_reader->sections().size() + 1);
  for (const auto& e : old_reader->sections()) {
    const pack::SectionEntry* n = fresh->find(e.kind, e.id);
    ASSERT_NE(n, nullptr) << fourcc_string(e.kind);
    EXPECT_EQ(n->checksum, e.checksum) << fourcc_string(e.kind);
    auto a = old_reader->stored_view(e);
    auto b = fresh->stored_view(*n);
    ASSERT_TRUE(a.ok() && b.ok());
    ASSERT_EQ(a->size(), b->size());
    EXPECT_EQ(std::memcmp(a->data(), b->data(), a->size()), 0) << fourcc_string(e.kind);
  }
  auto set = views::read_views(*fresh);
  ASSERT_TRUE(set.ok());
  EXPECT_EQ(set->views.at(0).name, "first");
  size_t files = 0;
  for ([[maybe_unused]] const auto& f : std::filesystem::directory_iterator(dir_)) ++files;
  EXPECT_EQ(files, 1u);  // the temporary file became the pack
}

TEST_F(PackRewrite, APackChangedSinceOpeningIsRefusedAndKept) {
  auto fp = fingerprint_pack(path_);
  auto reader = PackReader::open(path_);
  ASSERT_TRUE(fp.ok() && reader.ok());
  // Someone else saves first (same size, new bytes: a rebake, another window).
  auto bytes = read_all(path_);
  {
    auto other = PackReader::open(path_);
    auto ofp = fingerprint_pack(path_);
    const SectionChange c = views_change("theirs");
    ASSERT_TRUE(rewrite_pack(*other, *ofp, std::span(&c, 1)).ok());
  }
  const auto theirs = read_all(path_);
  ASSERT_NE(theirs, bytes);
  const SectionChange mine = views_change("mine");
  Status s = rewrite_pack(*reader, *fp, std::span(&mine, 1));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("changed on disk since it was opened"), std::string::npos) << s.error().message;
  EXPECT_EQ(read_all(path_), theirs);
  size_t leftovers = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir_)) leftovers += f.path().filename() != "p.limner";
  EXPECT_EQ(leftovers, 0u);  // the refused save removed its temporary file
}

TEST_F(PackRewrite, ATouchedPackIsRefusedToo) {
  auto fp = fingerprint_pack(path_);
  auto reader = PackReader::open(path_);
  ASSERT_TRUE(fp.ok() && reader.ok());
  const auto bytes = read_all(path_);
  struct timespec times[2] = {{0, UTIME_NOW}, {12345, 0}};  // same bytes, another modification time
  ASSERT_EQ(::utimensat(AT_FDCWD, path_.c_str(), times, 0), 0);
  const SectionChange c = views_change("mine");
  EXPECT_FALSE(rewrite_pack(*reader, *fp, std::span(&c, 1)).ok());
  EXPECT_EQ(read_all(path_), bytes);
}

TEST_F(PackRewrite, ANewPackThatFailsValidationIsNotWritten) {
  auto fp = fingerprint_pack(path_);
  auto reader = PackReader::open(path_);
  ASSERT_TRUE(fp.ok() && reader.ok());
  const auto bytes = read_all(path_);
  // OBJS replaced by a record count that disagrees with its bytes: validate must refuse it.
  const pack::SectionEntry* objs = reader->find(pack::kKindObjects);
  ASSERT_NE(objs, nullptr);
  SectionChange bad;
  bad.kind = objs->kind;
  bad.shape.element_type = objs->element_type, bad.shape.rank = objs->rank, bad.shape.channels = objs->channels;
  bad.shape.dims[0] = objs->dims[0] + 5;
  bad.bytes.resize(objs->raw_size);
  Status s = rewrite_pack(*reader, *fp, std::span(&bad, 1));
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(read_all(path_), bytes);
}

TEST_F(PackRewrite, AnOlderVersionIsRefusedNamingUpgrade) {
  test::FixtureOptions o;
  o.version_minor = 1;
  test::write_file(path_, test::make_fixture(o).pack);
  auto fp = fingerprint_pack(path_);
  auto reader = PackReader::open(path_);
  ASSERT_TRUE(fp.ok() && reader.ok());
  const SectionChange c = views_change("mine");
  Status s = rewrite_pack(*reader, *fp, std::span(&c, 1));
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().message.find("limner-bake upgrade"), std::string::npos) << s.error().message;
}

}  // namespace
}  // namespace limner

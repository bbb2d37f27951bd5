// Atomic writes: no temporary file is left behind and a failed write never leaves a partial target.
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "test_util.h"

namespace limner {
namespace fs = std::filesystem;
namespace {

class AtomicWrite : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_aw_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all);
    fs::remove_all(dir_);
  }
  size_t entries() const { return size_t(std::distance(fs::directory_iterator(dir_), fs::directory_iterator())); }
  static PackWriter writer() {
    PackWriter w;
    EXPECT_TRUE(w.add_json(pack::kKindMeta, 0, R"({"a":1})").ok());
    return w;
  }
  fs::path dir_;
};

TEST_F(AtomicWrite, LeavesOnlyTheTarget) {
  const std::string target = (dir_ / "p.limner").string();
  ASSERT_TRUE(writer().write_file(target).ok());
  EXPECT_EQ(entries(), 1u);
  EXPECT_TRUE(PackReader::open(target).ok());
  struct stat st {};
  ASSERT_EQ(stat(target.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0644u);
}

TEST_F(AtomicWrite, ReplacesAnExistingTargetWhole) {
  const std::string target = (dir_ / "p.limner").string();
  { std::ofstream(target) << "old contents"; }
  ASSERT_TRUE(writer().write_file(target).ok());
  EXPECT_EQ(entries(), 1u);
  EXPECT_TRUE(PackReader::open(target).ok());
}

TEST_F(AtomicWrite, MissingDirectoryFailsCleanly) {
  const std::string target = (dir_ / "nope" / "p.limner").string();
  Status s = writer().write_file(target);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, Errc::io_error);
  EXPECT_NE(s.error().message.find(target), std::string::npos) << s.error().message;
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicWrite, FailedRenameRemovesTheTemporaryFile) {
  // The target is a non-empty directory: the data is written, the rename fails, nothing remains.
  const fs::path target = dir_ / "p.limner";
  fs::create_directories(target / "inside");
  Status s = writer().write_file(target.string());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, Errc::io_error);
  EXPECT_EQ(entries(), 1u) << "only the directory that was there";
  EXPECT_TRUE(fs::is_directory(target / "inside"));
}

TEST_F(AtomicWrite, UnwritableDirectoryFailsCleanly) {
  if (geteuid() == 0) GTEST_SKIP() << "root ignores directory permissions";
  fs::permissions(dir_, fs::perms::owner_read | fs::perms::owner_exec);
  Status s = writer().write_file((dir_ / "p.limner").string());
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().code, Errc::io_error);
  fs::permissions(dir_, fs::perms::owner_all);
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicWrite, UncommittedStreamLeavesNothing) {
  const std::string target = (dir_ / "s.limner").string();
  {
    auto s = PackStreamWriter::create(target);
    ASSERT_TRUE(s.ok());
    std::vector<uint8_t> v(64, 1);
    SectionShape shape = test::shape3(pack::kElemU8, 4, 4, 4);
    shape.value_range[0] = shape.value_range[1] = 1;
    ASSERT_TRUE(s->add(pack::kKindVolume, 0, shape, test::bytes_of(v)).ok());
    EXPECT_EQ(entries(), 1u) << "the temporary file while writing";
  }
  EXPECT_EQ(entries(), 0u);
}

TEST_F(AtomicWrite, StreamCommitIsAtomicToo) {
  const std::string target = (dir_ / "s.limner").string();
  auto s = PackStreamWriter::create(target);
  ASSERT_TRUE(s.ok());
  EXPECT_FALSE(fs::exists(target)) << "the target appears only at commit";
  ASSERT_TRUE(s->commit().ok());
  EXPECT_FALSE(s->commit().ok()) << "commit twice";
  EXPECT_EQ(entries(), 1u);
  EXPECT_TRUE(PackReader::open(target).ok());
}

}  // namespace
}  // namespace limner

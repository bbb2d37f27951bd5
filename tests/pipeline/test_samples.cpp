// The samples as scripts/demo uses them. samples/abdomen: its example generator is deterministic
// (so a rebake reuses every object's cubes) and the recipe it feeds is valid against the shipped
// CT and labels. samples/brain: its committed examples are what its generator makes, and its
// recipe is valid against the Debian MRI and atlas.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(AbdomenSample, ExamplesAreDeterministicAndTheRecipeIsValid) {
  const fs::path sample = fs::path(LIMNER_SOURCE_DIR) / "samples" / "abdomen";
  const fs::path dir = fs::temp_directory_path() / ("limner_abdomen_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string make = "/usr/bin/python3 " + (sample / "make_examples.py").string() + " ";
  ASSERT_EQ(std::system((make + (dir / "examples").string() + " >/dev/null").c_str()), 0);
  ASSERT_EQ(std::system((make + (dir / "again").string() + " >/dev/null").c_str()), 0);
  int examples = 0;
  for (const auto& e : fs::directory_iterator(dir / "examples")) {
    ++examples;
    EXPECT_EQ(read_file(e.path()), read_file(dir / "again" / e.path().filename())) << e.path();
    EXPECT_GT(fs::file_size(e.path()), 10000u) << e.path();  // 256x256 of texture, not a flat fill
  }
  EXPECT_EQ(examples, 11);
  for (const char* f : {"abdomen.json", "ct.nii.gz", "labels.nii.gz"}) fs::copy_file(sample / f, dir / f);
  const std::string check =
      std::string(LIMNER_BAKE) + " bake " + (dir / "abdomen.json").string() + " --check >/dev/null";
  EXPECT_EQ(std::system(check.c_str()), 0);
  fs::remove_all(dir);
}

TEST(BrainSample, CommittedExamplesAreWhatTheScriptMakesAndTheRecipeIsValid) {
  const fs::path sample = fs::path(LIMNER_SOURCE_DIR) / "samples" / "brain";
  const fs::path dir = fs::temp_directory_path() / ("limner_brain_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string make =
      "/usr/bin/python3 " + (sample / "make_examples.py").string() + " " + dir.string() + " >/dev/null";
  ASSERT_EQ(std::system(make.c_str()), 0);
  int examples = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    ++examples;
    EXPECT_EQ(read_file(e.path()), read_file(sample / "examples" / e.path().filename())) << e.path();
    EXPECT_GT(fs::file_size(e.path()), 10000u) << e.path();
  }
  EXPECT_EQ(examples, 7);
  const std::string check =
      std::string(LIMNER_BAKE) + " bake " + (sample / "brain.json").string() + " --check >/dev/null";
  EXPECT_EQ(std::system(check.c_str()), 0);
  fs::remove_all(dir);
}

}  // namespace

// The program-binary cache: a first renderer stores its programs, a second one loads them, and
// the frames are identical; a damaged entry is ignored (compiled again), never used.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "gl_env.h"

namespace limner::test {
namespace {

namespace fs = std::filesystem;

TEST(ProgramCache, SecondRendererLoadsTheBinariesAndDrawsTheSameFrame) {
  const fs::path dir = fs::temp_directory_path() / ("limner_program_cache_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  ASSERT_EQ(setenv("LIMNER_PROGRAM_CACHE", dir.c_str(), 1), 0);
  const Fixture f = make_fixture();
  auto volume = [](limner_renderer* r) { limner_set_mode(r, LIMNER_MODE_VOLUME); };
  const Image first = render_pack(f.pack, 48, 48, volume);
  size_t entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path().extension() == ".bin";
  EXPECT_EQ(entries, 2u) << "only the gradient pass (the fixture derives its gradients) and the volume program were "
                            "needed, so only they are built and stored";
  const fs::path entry = fs::directory_iterator(dir)->path();
  const auto stored_at = fs::last_write_time(entry);
  const Image second = render_pack(f.pack, 48, 48, volume);
  EXPECT_EQ(first.rgba, second.rgba);
  EXPECT_EQ(fs::last_write_time(entry), stored_at) << "a cache hit stores nothing again";
  for (const auto& e : fs::directory_iterator(dir)) {  // damage every entry: it must be rebuilt, not used
    std::ofstream(e.path(), std::ios::binary | std::ios::trunc) << "not a program binary";
  }
  const Image third = render_pack(f.pack, 48, 48, volume);
  EXPECT_EQ(first.rgba, third.rgba);
  EXPECT_GT(fs::file_size(entry), 100u) << "the damaged entry is replaced by the rebuilt program";
  unsetenv("LIMNER_PROGRAM_CACHE");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace limner::test

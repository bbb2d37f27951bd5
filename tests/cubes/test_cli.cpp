// limner-bake cubes / compose / tile end to end, including bad input (exit code, no output).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "limner/cubes.h"
#include "limner/pack.h"
#include "synthetic.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

const std::string kEngineFull = std::string(LIMNER_SHARED_DATA) + "/volumes/engine_ct_256x256x128_u8.nii.gz";
// A 64x64x40 crop of the engine CT written once, so each run reads a small file.
std::string kEngine;

class CubesCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    kEngine =
        (fs::temp_directory_path() / ("limner_cubes_cli_engine_" + std::to_string(::getpid()) + ".nii.gz")).string();
    auto full = read_volume(kEngineFull);
    ASSERT_TRUE(full.ok()) << full.error().message;
    ASSERT_TRUE(write_nifti(kEngine, crop(*full, Box{{80, 96, 0}, {64, 64, 40}})).ok());
  }
  static void TearDownTestSuite() { fs::remove(kEngine); }
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_cubes_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  static int run(const std::string& args) {
    const std::string cmd = std::string(LIMNER_BAKE) + " " + args + " >/dev/null 2>&1";
    const int rc = std::system(cmd.c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  fs::path dir_;
};

std::vector<std::byte> section_bytes(const PackReader& r, uint32_t kind) {
  const pack::SectionEntry* e = r.find(kind);
  if (!e) return {};
  auto d = r.read(*e, true);
  if (!d) return {};
  return {d->bytes().begin(), d->bytes().end()};
}

TEST_F(CubesCli, CubesComposeTileOnARealSample) {
  const std::string pack = path("engine.limner"), report = path("r.json");
  ASSERT_EQ(run("cubes --sample " + kEngine + " --box 16,16,0,40,40,40 --cube 8 --seed 4 --tiling 6,5,4 --out " + pack +
                " --report " + report),
            0);
  auto reader = PackReader::open(pack);
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  EXPECT_TRUE(reader->validate().ok());
  auto cubes = read_cube_pack(pack);
  ASSERT_TRUE(cubes.ok()) << cubes.error().message;
  EXPECT_EQ(cubes->set.cube_size, 8);
  EXPECT_EQ(cubes->set.channels, 1);  // scalar sample restored from grey
  EXPECT_EQ(cubes->tiling.dims, (std::array<uint32_t, 3>{6, 5, 4}));
  EXPECT_TRUE(validate_tiling(cubes->tiling).ok());
  EXPECT_EQ(std::string(cubes->object.name).rfind("limner_cubes_cli_engine_", 0), 0u);
  EXPECT_EQ(cubes->object.flags & pack::kObjectHasCubes, pack::kObjectHasCubes);
  std::ifstream rf(report);
  std::string text((std::istreambuf_iterator<char>(rf)), {});
  EXPECT_NE(text.find("face_ratio"), std::string::npos);
  EXPECT_NE(text.find("cut_error"), std::string::npos);

  // Compose larger than the stored tiling: a new tiling of the pack's seed is made.
  const std::string tex = path("tex.nii.gz");
  ASSERT_EQ(run("compose " + pack + " --size 72,40,20 --out " + tex), 0);
  auto v = read_volume(tex);
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->grid.dims, (std::array<int64_t, 3>{72, 40, 20}));
  EXPECT_EQ(v->channels, 1);

  const std::string t = path("t.nii.gz");
  ASSERT_EQ(run("tile --dims 5,3,1 --seed 9 --out " + t), 0);
  auto labels = read_labels(t);
  ASSERT_TRUE(labels.ok()) << labels.error().message;
  Tiling back;
  back.dims = {5, 3, 1};
  for (int32_t l : labels->labels) back.cells.push_back(uint16_t(l));
  EXPECT_TRUE(validate_tiling(back).ok());
  auto same = make_tiling({5, 3, 1}, 2, 9);
  EXPECT_EQ(back.cells, same->cells);
}

TEST_F(CubesCli, SameSeedSameAtlasAndTiling) {
  const std::string a = path("a.limner"), b = path("b.limner"), c = path("c.limner");
  const std::string args = "cubes --sample " + kEngine + " --box 16,16,0,40,40,40 --cube 8 --seed 11 --edges volumes";
  ASSERT_EQ(run(args + " --out " + a), 0);
  ASSERT_EQ(run(args + " --out " + b), 0);
  ASSERT_EQ(run("cubes --sample " + kEngine + " --box 16,16,0,40,40,40 --cube 8 --seed 12 --out " + c), 0);
  auto ra = PackReader::open(a), rb = PackReader::open(b), rc = PackReader::open(c);
  ASSERT_TRUE(ra.ok() && rb.ok() && rc.ok());
  EXPECT_EQ(section_bytes(*ra, pack::kKindAtlas), section_bytes(*rb, pack::kKindAtlas));
  EXPECT_EQ(section_bytes(*ra, pack::kKindTiling), section_bytes(*rb, pack::kKindTiling));
  EXPECT_EQ(section_bytes(*ra, pack::kKindObjects), section_bytes(*rb, pack::kKindObjects));
  EXPECT_FALSE(section_bytes(*ra, pack::kKindAtlas).empty());
  EXPECT_NE(section_bytes(*ra, pack::kKindAtlas), section_bytes(*rc, pack::kKindAtlas));
}

TEST_F(CubesCli, RgbSampleGivesRgbTexture) {
  const std::string sample = path("rgb.nii.gz"), pack = path("rgb.limner"), tex = path("tex.nii.gz");
  Volume v = test::smooth_field(24, 3, 5, 0.8);
  v.stored_type = VoxelType::rgb8;
  ASSERT_TRUE(write_nifti(sample, v).ok());
  ASSERT_EQ(run("cubes --sample " + sample + " --cube 8 --edges none --sharpen 0.5 --out " + pack), 0);
  ASSERT_EQ(run("compose " + pack + " --size 20,20,20 --scale 10 --seed 3 --out " + tex), 0);
  auto t = read_volume(tex);
  ASSERT_TRUE(t.ok()) << t.error().message;
  EXPECT_EQ(t->channels, 3);
  EXPECT_EQ(t->grid.dims, (std::array<int64_t, 3>{20, 20, 20}));
}

TEST_F(CubesCli, BadInputFailsWithoutOutput) {
  const std::string out = path("out.limner"), tex = path("tex.nii.gz"), rep = path("r.json");
  const std::string engine = "cubes --sample " + kEngine;
  // sample smaller than two cubes on an axis
  EXPECT_NE(run(engine + " --box 0,0,0,40,40,10 --cube 8 --out " + out + " --report " + rep), 0);
  // cube size below 4, above the sample
  EXPECT_NE(run(engine + " --box 16,16,0,40,40,40 --cube 3 --out " + out), 0);
  EXPECT_NE(run(engine + " --box 16,16,0,40,40,40 --cube 64 --out " + out), 0);
  // box outside the volume, bad edge mode, unreadable sample
  EXPECT_NE(run(engine + " --box 250,0,0,40,40,40 --out " + out), 0);
  EXPECT_NE(run(engine + " --box 16,16,0,40,40,40 --cube 8 --edges sometimes --out " + out), 0);
  EXPECT_NE(run("cubes --sample " + path("missing.nii.gz") + " --out " + out), 0);
  // tiling dims of zero
  EXPECT_NE(run(engine + " --box 16,16,0,40,40,40 --cube 8 --tiling 0,4,4 --out " + out), 0);
  EXPECT_NE(run("tile --dims 0,4,4 --seed 1 --out " + path("t.nii.gz")), 0);
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(rep));
  EXPECT_FALSE(fs::exists(path("t.nii.gz")));
  // compose: not a pack, a pack without cubes, bad size
  EXPECT_NE(run("compose " + kEngine + " --size 8,8,8 --out " + tex), 0);
  EXPECT_NE(run("compose " + path("missing.limner") + " --size 8,8,8 --out " + tex), 0);
  {
    PackWriter w;
    ASSERT_TRUE(w.add_json(pack::kKindMeta, 0, "{}").ok());
    ASSERT_TRUE(w.write_file(path("empty.limner")).ok());
  }
  EXPECT_NE(run("compose " + path("empty.limner") + " --size 8,8,8 --out " + tex), 0);
  ASSERT_EQ(run(engine + " --box 16,16,0,40,40,40 --cube 8 --out " + out), 0);
  EXPECT_NE(run("compose " + out + " --size 8,0,8 --out " + tex), 0);
  EXPECT_NE(run("compose " + out + " --size 8,8,8 --scale -2 --out " + tex), 0);
  EXPECT_FALSE(fs::exists(tex));
  // Nothing temporary left behind.
  for (const auto& e : fs::directory_iterator(dir_)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "out.limner" || name == "empty.limner") << name;
  }
}

}  // namespace
}  // namespace limner

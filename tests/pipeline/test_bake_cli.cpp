// limner-bake bake on bad sample input: one line naming the field and the file, exit 1, no pack.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "limner/pack.h"
#include "limner/pack_views.h"
#include "limner/volume.h"

namespace limner {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kX = 32, kY = 20, kZ = 20;

Volume volume(int channels, std::array<int64_t, 3> dims = {kX, kY, kZ}) {
  Volume v;
  v.grid.dims = dims;
  v.channels = channels;
  v.data.resize(size_t(v.grid.voxel_count() * channels));
  for (size_t i = 0; i < v.data.size(); ++i) v.data[i] = channels == 1 ? float(i % 97) : float(i % 11) / 10.f;
  return v;
}

LabelVolume labels(std::array<int64_t, 3> dims) {
  LabelVolume l;
  l.grid.dims = dims;
  l.labels.assign(size_t(dims[0] * dims[1] * dims[2]), 1);
  return l;
}

class BakeCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_bake_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    ASSERT_TRUE(write_nifti(path("vol.nii.gz"), volume(1)).ok());
    ASSERT_TRUE(write_nifti(path("other.nii.gz"), volume(1)).ok());
    ASSERT_TRUE(write_nifti(path("rgb.nii.gz"), volume(3)).ok());
    ASSERT_TRUE(write_nifti_labels(path("lab.nii.gz"), labels({kX, kY, kZ})).ok());
    ASSERT_TRUE(write_nifti_labels(path("lab_narrow.nii.gz"), labels({kX - 2, kY, kZ})).ok());
    // What the old RGB code assumed: three entries per voxel along x.
    ASSERT_TRUE(write_nifti_labels(path("lab_triple.nii.gz"), labels({3 * kX, kY, kZ})).ok());
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  // Bakes a one-object recipe with `sample` as the object's sample; returns the exit code and
  // leaves stderr in err_.
  int bake(const std::string& sample, int cube_size = 4, const std::string& options = "") {
    std::ofstream(path("r.json")) << R"({"volume": "vol.nii.gz", "labels": "lab.nii.gz", "objects": [
        {"name": "a", "label": 1, "cube_size": )"
                                  << cube_size << R"(, "sample": )" << sample << "}]}";
    const std::string cmd = std::string(LIMNER_BAKE) + " bake " + path("r.json") + " --out " + path("out.limner") +
                            " " + options + " >" + path("stdout.txt") + " 2>" + path("stderr.txt");
    const int rc = std::system(cmd.c_str());
    std::ifstream e(path("stderr.txt"));
    std::stringstream ss;
    ss << e.rdbuf();
    err_ = ss.str();
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  }
  // One line that names `field` and `file`; no pack and no temporary left.
  void expect_refused(const std::string& field, const std::string& file) {
    EXPECT_EQ(std::count(err_.begin(), err_.end(), '\n'), 1) << err_;
    EXPECT_NE(err_.find(field), std::string::npos) << err_;
    EXPECT_NE(err_.find(file), std::string::npos) << err_;
    EXPECT_FALSE(fs::exists(path("out.limner")));
    for (const auto& f : fs::directory_iterator(dir_))
      EXPECT_EQ(f.path().filename().string().find(".tmp"), std::string::npos) << f.path();
  }
  fs::path dir_;
  std::string err_;
};

TEST_F(BakeCli, SampleVolumeOnAnotherGridThanItsLabels) {
  EXPECT_EQ(bake(R"({"volume": "other.nii.gz", "labels": "lab_narrow.nii.gz"})"), 1);
  expect_refused("objects[0] (a).sample.labels: grids differ", "lab_narrow.nii.gz");
  EXPECT_NE(err_.find("other.nii.gz is 32x20x20 voxels but lab_narrow.nii.gz is 30x20x20"), std::string::npos) << err_;
}

TEST_F(BakeCli, RgbSampleWithLabelsOfItsChannelCount) {
  EXPECT_EQ(bake(R"({"volume": "rgb.nii.gz", "labels": "lab_triple.nii.gz"})"), 1);
  expect_refused("objects[0] (a).sample.labels: grids differ", "lab_triple.nii.gz");
  EXPECT_NE(err_.find("rgb.nii.gz is 32x20x20 voxels"), std::string::npos) << err_;
}

TEST_F(BakeCli, RgbVolumeGivenAsSampleLabels) {
  EXPECT_EQ(bake(R"({"volume": "other.nii.gz", "labels": "rgb.nii.gz"})"), 1);
  expect_refused("objects[0] (a).sample.labels:", "rgb.nii.gz");
  EXPECT_NE(err_.find("labels must be scalar"), std::string::npos) << err_;
}

TEST_F(BakeCli, BoxOutsideTheVolume) {
  EXPECT_EQ(bake(R"({"box": [20, 0, 0, 16, 16, 16]})"), 1);
  expect_refused("objects[0] (a).sample.box: 16x16x16 at (20,0,0) exceeds vol.nii.gz (32x20x20 voxels) along x",
                 "vol.nii.gz");
  EXPECT_EQ(bake(R"({"volume": "rgb.nii.gz", "box": [0, 0, 10, 16, 16, 16]})"), 1);
  expect_refused("objects[0] (a).sample.box: 16x16x16 at (0,0,10) exceeds rgb.nii.gz (32x20x20 voxels) along z",
                 "rgb.nii.gz");
}

TEST_F(BakeCli, SampleLabelThatIsAbsent) {
  EXPECT_EQ(bake(R"({"label": 7})"), 1);
  expect_refused("objects[0] (a).sample.label: label 7 is absent from lab.nii.gz", "lab.nii.gz");
  EXPECT_EQ(bake(R"({"volume": "other.nii.gz", "label": 1})"),
            1);  // the recipe's labels are not on other.nii.gz
  expect_refused("objects[0] (a).sample.label: other.nii.gz has no labels here", "other.nii.gz");
}

TEST_F(BakeCli, VolumeSmallerThanTwoCubes) {
  EXPECT_EQ(bake(R"("auto")", 16), 1);
  expect_refused(
      "objects[0] (a): the sample volume vol.nii.gz is 32x20x20 voxels, smaller than two cubes (32 "
      "voxels) along y",
      "vol.nii.gz");
}

TEST_F(BakeCli, TheSameInputsBakeWhenTheyFit) {
  EXPECT_EQ(bake(R"({"volume": "rgb.nii.gz", "labels": "lab.nii.gz"})"), 0) << err_;
  EXPECT_TRUE(fs::exists(path("out.limner")));
}

// --max-dim 16 on the 32x20x20 scan: factors 2, 2, 2, a 16x10x10 pack at twice the spacing, the
// level in META, and a box given on the scan's voxels halved with it (it would exceed the level).
TEST_F(BakeCli, MaxDimBakesASmallerLevel) {
  ASSERT_EQ(bake(R"({"box": [8, 0, 0, 24, 20, 20]})", 4, "--max-dim 16"), 0) << err_;
  EXPECT_NE(err_.find("a smaller level: 16x10x10 voxels"), std::string::npos) << err_;
  auto reader = PackReader::open(path("out.limner"));
  ASSERT_TRUE(reader.ok()) << reader.error().message;
  auto v = read_volume(*reader);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ(v->dims, (std::array<uint32_t, 3>{16, 10, 10}));
  EXPECT_EQ(v->spacing, (std::array<float, 3>{2, 2, 2}));
  auto meta = reader->read(*reader->find(pack::kKindMeta));
  ASSERT_TRUE(meta.ok());
  const auto json = nlohmann::json::parse(std::string(reinterpret_cast<const char*>(meta->data()), meta->size()));
  EXPECT_EQ(json["volume"]["level"], nlohmann::json::parse("[2, 2, 2]")) << json["volume"].dump();
  EXPECT_TRUE(reader->validate().ok());
}

}  // namespace
}  // namespace limner

namespace limner {
namespace {

// A truncated .nii.gz is refused as truncated by `bake` and `transfer`, before any work on it
// (transfer used to fail later, for the wrong reason, on the zero-filled voxels).
TEST_F(BakeCli, TruncatedVolumeIsRefusedAsTruncated) {
  {
    std::ifstream in(path("vol.nii.gz"), std::ios::binary);
    std::string whole((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::ofstream(path("cut.nii.gz"), std::ios::binary) << whole.substr(0, whole.size() / 2);
  }
  std::ofstream(path("r.json"))
      << R"({"volume": "cut.nii.gz", "objects": [{"name": "a", "value_range": [0, 50], "cube_size": 4}]})";
  const auto run = [&](const std::string& args) {
    const int rc = std::system((std::string(LIMNER_BAKE) + " " + args + " 2>" + path("stderr.txt")).c_str());
    std::ifstream e(path("stderr.txt"));
    err_.assign((std::istreambuf_iterator<char>(e)), std::istreambuf_iterator<char>());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  };
  const std::string want = "cut.nii.gz: truncated: got ";
  const std::string of = " of " + std::to_string(352 + kX * kY * kZ * 4) + " bytes";
  EXPECT_EQ(run("bake " + path("r.json") + " --out " + path("out.limner")), 1);
  expect_refused(want, of);
  EXPECT_EQ(run("transfer --source " + path("cut.nii.gz") + " --box 0,0,0,8,8,8 --example " + path("rgb.nii.gz") +
                " --out " + path("out.limner")),
            1);
  expect_refused(want, of);
}

}  // namespace
}  // namespace limner

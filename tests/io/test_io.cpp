// Volume, label and image I/O: round trips and the real files in ../shared/data.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "limner/volume.h"

namespace fs = std::filesystem;

namespace limner {
namespace {

const std::string kData = LIMNER_TEST_DATA;

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() / ("limner_io_" + std::to_string(getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_bytes(const std::string& path, const void* data, size_t size) {
  std::ofstream out(path, std::ios::binary);
  out.write(static_cast<const char*>(data), static_cast<std::streamsize>(size));
}
void write_text(const std::string& path, const std::string& text) { write_bytes(path, text.data(), text.size()); }

VolumeGrid test_grid() {
  VolumeGrid g;
  g.dims = {7, 5, 3};
  g.spacing = {0.5f, 0.75f, 2.0f};
  g.affine = {{{-0.5, 0, 0, 10.0}, {0, 0.75, 0, -20.0}, {0, 0, 2.0, 5.0}}};
  return g;
}

void expect_grid_eq(const VolumeGrid& a, const VolumeGrid& b) {
  EXPECT_EQ(a.dims, b.dims);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a.spacing[c], b.spacing[c], 1e-5);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(a.affine[r][c], b.affine[r][c], 1e-4) << r << "," << c;
}

TEST(Nifti, ScalarFloatRoundTrip) {
  TempDir dir;
  Volume v;
  v.grid = test_grid();
  for (int64_t i = 0; i < v.grid.voxel_count(); ++i) v.data.push_back(static_cast<float>(i) * 0.25f - 3.0f);
  for (const char* name : {"scalar.nii", "scalar.nii.gz"}) {
    ASSERT_TRUE(write_nifti(dir / name, v).ok());
    auto back = read_volume(dir / name);
    ASSERT_TRUE(back.ok()) << back.error().message;
    expect_grid_eq(back->grid, v.grid);
    EXPECT_EQ(back->channels, 1);
    EXPECT_EQ(back->stored_type, VoxelType::f32);
    EXPECT_EQ(back->data, v.data);
  }
  // Nothing but the outputs is left in the directory (temporaries renamed away).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 2);
}

TEST(Nifti, Rgb24RoundTrip) {
  TempDir dir;
  Volume v;
  v.grid = test_grid();
  v.channels = 3;
  for (int64_t i = 0; i < v.grid.voxel_count() * 3; ++i) v.data.push_back(static_cast<float>((i * 37) % 256) / 255.0f);
  ASSERT_TRUE(write_nifti(dir / "rgb.nii.gz", v).ok());
  auto back = read_volume(dir / "rgb.nii.gz");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_grid_eq(back->grid, v.grid);
  EXPECT_EQ(back->channels, 3);
  EXPECT_EQ(back->stored_type, VoxelType::rgb8);
  ASSERT_EQ(back->data.size(), v.data.size());
  for (size_t i = 0; i < v.data.size(); ++i) ASSERT_NEAR(back->data[i], v.data[i], 1e-6);
  // The header says RGB24, 24 bits, no intent, an sform, NIfTI-1 single file (nibabel, FSLeyes).
  ASSERT_TRUE(write_nifti(dir / "rgb.nii", v).ok());
  char header[348];
  std::ifstream raw(dir / "rgb.nii", std::ios::binary);
  ASSERT_TRUE(raw.read(header, sizeof header).good());
  auto i16 = [&](int offset) {
    int16_t x;
    std::memcpy(&x, header + offset, 2);
    return x;
  };
  EXPECT_EQ(i16(68), 0);    // intent_code
  EXPECT_EQ(i16(70), 128);  // datatype DT_RGB24
  EXPECT_EQ(i16(72), 24);   // bitpix
  EXPECT_EQ(i16(254), 1);   // sform_code scanner
  EXPECT_EQ(std::string(header + 344, 3), "n+1");
}

TEST(Nifti, LabelsRoundTripAndFloatLabelsRejected) {
  TempDir dir;
  LabelVolume labels;
  labels.grid = test_grid();
  for (int64_t i = 0; i < labels.grid.voxel_count(); ++i) labels.labels.push_back(static_cast<int32_t>(i % 5) * 1000);
  ASSERT_TRUE(write_nifti_labels(dir / "labels.nii.gz", labels).ok());
  auto back = read_labels(dir / "labels.nii.gz");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->labels, labels.labels);
  Volume f;
  f.grid = test_grid();
  f.data.assign(f.grid.voxel_count(), 2.0f);
  ASSERT_TRUE(write_nifti(dir / "integral.nii", f).ok());
  EXPECT_TRUE(read_labels(dir / "integral.nii").ok());  // float but integral: accepted
  f.data[4] = 1.5f;
  ASSERT_TRUE(write_nifti(dir / "float.nii", f).ok());
  auto bad = read_labels(dir / "float.nii");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("float.nii"), std::string::npos);
  EXPECT_NE(bad.error().message.find("integers"), std::string::npos);
}

TEST(Nifti, WriteFailureLeavesNothing) {
  Volume v;
  v.grid = test_grid();
  v.data.assign(v.grid.voxel_count(), 1.0f);
  EXPECT_FALSE(write_nifti("/nonexistent-dir/out.nii.gz", v).ok());
  EXPECT_FALSE(write_nifti("out.png", v).ok());
}

TEST(Raw, SidecarLittleAndBigEndian) {
  TempDir dir;
  const int16_t values[8] = {0, 1, -2, 300, -32768, 32767, 7, 8};
  uint8_t big[16];
  for (int i = 0; i < 8; ++i) {
    const uint16_t u = static_cast<uint16_t>(values[i]);
    big[i * 2] = static_cast<uint8_t>(u >> 8), big[i * 2 + 1] = static_cast<uint8_t>(u & 0xff);
  }
  write_bytes(dir / "be.raw", big, sizeof big);
  write_text(dir / "be.json", R"({"dims":[2,2,2],"type":"int16","byte_order":"big","spacing":[1,2,3]})");
  auto v = read_volume(dir / "be.raw");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->grid.dims, (std::array<int64_t, 3>{2, 2, 2}));
  EXPECT_FLOAT_EQ(v->grid.spacing[2], 3.0f);
  EXPECT_EQ(v->stored_type, VoxelType::i16);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(v->data[i], values[i]);

  write_bytes(dir / "le.raw", values, sizeof values);
  write_text(dir / "le.raw.json", R"({"dims":[2,2,2],"type":"int16"})");
  auto le = read_volume(dir / "le.raw");
  ASSERT_TRUE(le.ok());
  for (int i = 0; i < 8; ++i) EXPECT_EQ(le->data[i], values[i]);

  write_text(dir / "short.raw.json", R"({"dims":[3,2,2],"type":"int16"})");
  write_bytes(dir / "short.raw", values, sizeof values);
  auto bad = read_volume(dir / "short.raw");
  ASSERT_FALSE(bad.ok());
  EXPECT_NE(bad.error().message.find("short.raw"), std::string::npos);
  write_bytes(dir / "nosidecar.raw", values, sizeof values);
  EXPECT_NE(read_volume(dir / "nosidecar.raw").error().message.find("sidecar"), std::string::npos);
  write_text(dir / "badtype.raw.json", R"({"dims":[2,2,2],"type":"complex"})");
  write_bytes(dir / "badtype.raw", values, sizeof values);
  EXPECT_NE(read_volume(dir / "badtype.raw").error().message.find("unsupported type 'complex'"), std::string::npos);
}

TEST(Raw, RealHeadsqWithSidecar) {
  TempDir dir;
  fs::create_symlink(kData + "/volumes/headsq_mr_64x64x93_i16le.raw", dir.path() / "headsq.raw");
  write_text(dir / "headsq.raw.json",
             R"({"dims":[64,64,93],"type":"int16","byte_order":"little","spacing":[3.2,3.2,1.5]})");
  auto v = read_volume(dir / "headsq.raw");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->grid.dims, (std::array<int64_t, 3>{64, 64, 93}));
  EXPECT_FLOAT_EQ(v->grid.spacing[0], 3.2f);
  EXPECT_FLOAT_EQ(v->grid.spacing[2], 1.5f);
  const auto [lo, hi] = std::minmax_element(v->data.begin(), v->data.end());
  EXPECT_EQ(*lo, 0.0f);
  EXPECT_EQ(*hi, 3926.0f);  // PROVENANCE: values 0..3926
}

TEST(Vdb, RoundTrip) {
  TempDir dir;
  Volume v;
  v.grid = test_grid();
  for (int64_t i = 0; i < v.grid.voxel_count(); ++i) v.data.push_back(i % 3 == 0 ? 0.0f : static_cast<float>(i));
  v.data[0] = 0.0f;  // zero corner: dims must still survive
  ASSERT_TRUE(write_vdb(dir / "v.vdb", v).ok());
  auto back = read_volume(dir / "v.vdb");
  ASSERT_TRUE(back.ok()) << back.error().message;
  expect_grid_eq(back->grid, v.grid);
  EXPECT_EQ(back->data, v.data);
}

TEST(RealData, ToothNrrdBigEndianDetached) {
  auto v = read_volume(kData + "/volumes/tooth.nhdr");
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_EQ(v->grid.dims, (std::array<int64_t, 3>{103, 94, 161}));
  EXPECT_EQ(v->stored_type, VoxelType::u16);
  for (float s : v->grid.spacing) EXPECT_FLOAT_EQ(s, 1.0f);
  const auto [lo, hi] = std::minmax_element(v->data.begin(), v->data.end());
  EXPECT_EQ(*lo, 0.0f);
  EXPECT_EQ(*hi, 1300.0f);  // read as little-endian it would reach far above 1300
}

TEST(RealData, PyradiomicsGzipNrrd) {
  auto image = read_volume(kData + "/segmented/pyradiomics_brain1_image.nrrd");
  ASSERT_TRUE(image.ok()) << image.error().message;
  EXPECT_EQ(image->grid.dims, (std::array<int64_t, 3>{256, 256, 25}));
  EXPECT_EQ(image->stored_type, VoxelType::i16);
  EXPECT_NEAR(image->grid.spacing[0], 0.78125, 1e-5);
  EXPECT_NEAR(image->grid.spacing[1], 0.78125, 1e-5);
  EXPECT_NEAR(image->grid.spacing[2], 6.5, 1e-4);
  auto label = read_labels(kData + "/segmented/pyradiomics_brain1_label.nrrd");
  ASSERT_TRUE(label.ok()) << label.error().message;
  EXPECT_TRUE(check_same_grid(image->grid, "brain1_image.nrrd", label->grid, "brain1_label.nrrd").ok());
  EXPECT_GT(std::count_if(label->labels.begin(), label->labels.end(), [](int32_t l) { return l != 0; }), 0);
  auto breast = read_volume(kData + "/segmented/pyradiomics_breast1_image.nrrd");
  ASSERT_TRUE(breast.ok());
  EXPECT_EQ(breast->grid.dims, (std::array<int64_t, 3>{45, 120, 21}));
  EXPECT_NEAR(breast->grid.spacing[2], 2.1, 1e-3);
}

TEST(RealData, Seg3dMasksAndMri) {
  auto brain = read_labels(kData + "/segmented/seg3d_head_mask_Brain.nrrd");
  ASSERT_TRUE(brain.ok()) << brain.error().message;
  EXPECT_EQ(brain->grid.dims, (std::array<int64_t, 3>{160, 232, 160}));
  EXPECT_NEAR(brain->grid.spacing[0], 1.0, 1e-5);
  EXPECT_NEAR(brain->grid.spacing[1], 0.898437, 1e-5);
  EXPECT_NEAR(brain->grid.spacing[2], 0.898437, 1e-5);
  EXPECT_EQ(*std::max_element(brain->labels.begin(), brain->labels.end()), 1);
  auto mr = read_volume(kData + "/segmented/seg3d_head_mr_160x232x160.nii.gz");
  ASSERT_TRUE(mr.ok()) << mr.error().message;
  EXPECT_EQ(mr->grid.dims, brain->grid.dims);
  EXPECT_EQ(mr->stored_type, VoxelType::u8);
  // scl_slope 2.00784 applied: values exceed the uint8 range and are multiples of the slope.
  const float hi = *std::max_element(mr->data.begin(), mr->data.end());
  EXPECT_GT(hi, 255.0f);
  EXPECT_NEAR(
      std::fmod(hi / 2.00784f, 1.0f) < 0.5f ? std::fmod(hi / 2.00784f, 1.0f) : 1 - std::fmod(hi / 2.00784f, 1.0f), 0,
      1e-3);
  // Same dims, but the MRI is flipped in x and y against the masks: the check must say so.
  const Status grid = check_same_grid(mr->grid, "MR.nii.gz", brain->grid, "Brain.nrrd");
  ASSERT_FALSE(grid.ok());
  EXPECT_NE(grid.error().message.find("MR.nii.gz"), std::string::npos);
  EXPECT_NE(grid.error().message.find("Brain.nrrd"), std::string::npos);
}

TEST(RealData, TotalSegNifti) {
  auto ct = read_volume(kData + "/segmented/totalseg_abdomen_ct_122x101x30_i16.nii.gz");
  ASSERT_TRUE(ct.ok()) << ct.error().message;
  EXPECT_EQ(ct->grid.dims, (std::array<int64_t, 3>{122, 101, 30}));
  EXPECT_EQ(ct->stored_type, VoxelType::i16);
  for (float s : ct->grid.spacing) EXPECT_NEAR(s, 3.0, 1e-4);
  const auto [lo, hi] = std::minmax_element(ct->data.begin(), ct->data.end());
  EXPECT_EQ(*lo, -1100.0f);
  EXPECT_EQ(*hi, 1207.0f);
  auto seg = read_labels(kData + "/segmented/totalseg_abdomen_ct_seg_122x101x30_u8.nii.gz");
  ASSERT_TRUE(seg.ok());
  EXPECT_TRUE(check_same_grid(ct->grid, "ct", seg->grid, "seg").ok());
  auto mr_seg = read_labels(kData + "/segmented/totalseg_abdomen_mr_seg_117x91x20_u8.nii.gz");
  ASSERT_TRUE(mr_seg.ok());
  const Status mismatch = check_same_grid(ct->grid, "ct.nii.gz", mr_seg->grid, "mr_seg.nii.gz");
  ASSERT_FALSE(mismatch.ok());
  EXPECT_NE(mismatch.error().message.find("122x101x30"), std::string::npos);
  EXPECT_NE(mismatch.error().message.find("117x91x20"), std::string::npos);
}

TEST(Volume, CropCopiesTheBoxAndShiftsTheAffine) {
  Volume v;
  v.grid = test_grid();
  for (int64_t i = 0; i < v.grid.voxel_count(); ++i) v.data.push_back(static_cast<float>(i));
  const Box box{{2, 1, 1}, {3, 2, 2}};
  const Volume c = crop(v, box);
  EXPECT_EQ(c.grid.dims, box.size);
  EXPECT_EQ(c.data[c.grid.index(1, 1, 1)], v.data[v.grid.index(3, 2, 2)]);
  EXPECT_NEAR(c.grid.affine[0][3], 10.0 - 0.5 * 2, 1e-9);
  EXPECT_NEAR(c.grid.affine[2][3], 5.0 + 2.0 * 1, 1e-9);
}

// A linear function of position in mm stays exact under trilinear resampling, away from the
// clamped border: the cubic voxels show the same field at their own centres.
// --max-dim: whole factors per axis, block means (rounded for integer scans) and majorities, the
// grid's spacing and affine on the blocks' centres; an axis that fits keeps factor 1.
TEST(Volume, DownsampleAveragesBlocksAndKeepsTheGridInMillimetres) {
  Volume v;
  v.grid.dims = {5, 4, 2};  // x: blocks of 2, 2 and a partial 1; y: 2 and 2; z fits
  v.grid.spacing = {0.5f, 1, 3};
  v.grid.affine = {{{0.5, 0, 0, 10}, {0, 1, 0, 20}, {0, 0, 3, 30}}};
  v.stored_type = VoxelType::i16;
  for (int64_t z = 0; z < 2; ++z)
    for (int64_t y = 0; y < 4; ++y)
      for (int64_t x = 0; x < 5; ++x) v.data.push_back(float(x + 10 * y + 100 * z));
  const auto f = downsample_factors(v.grid, 3);
  EXPECT_EQ(f, (std::array<int64_t, 3>{2, 2, 1}));
  EXPECT_EQ(downsample_factors(v.grid, 0), (std::array<int64_t, 3>{1, 1, 1}));
  const Volume d = downsample(v, f);
  EXPECT_EQ(d.grid.dims, (std::array<int64_t, 3>{3, 2, 2}));
  EXPECT_EQ(d.grid.spacing, (std::array<float, 3>{1, 2, 3}));
  // block (0,0,0): x 0..1, y 0..1 -> mean of 0, 1, 10, 11 = 5.5 -> 6 (rounded: an i16 scan)
  EXPECT_EQ(d.data[size_t(d.grid.index(0, 0, 0))], 6.0f);
  // block (2,1,1): x 4, y 2..3, z 1 -> mean of 124, 134 = 129 (the partial block's own voxels)
  EXPECT_EQ(d.data[size_t(d.grid.index(2, 1, 1))], 129.0f);
  // voxel (0,0,0)'s centre is the centre of old voxels 0..1: origin + 0.5 old voxels on x and y
  EXPECT_DOUBLE_EQ(d.grid.affine[0][3], 10.25);
  EXPECT_DOUBLE_EQ(d.grid.affine[1][3], 20.5);
  EXPECT_DOUBLE_EQ(d.grid.affine[2][3], 30.0);
  EXPECT_DOUBLE_EQ(d.grid.affine[0][0], 1.0);
  v.stored_type = VoxelType::f32;
  EXPECT_EQ(downsample(v, f).data[0], 5.5f);  // a float scan keeps the exact mean

  LabelVolume l;
  l.grid = v.grid;
  l.labels.assign(size_t(v.grid.voxel_count()), 0);
  l.labels[size_t(v.grid.index(0, 0, 0))] = 7;  // one of four: background wins the block
  for (int64_t x = 2; x < 4; ++x) l.labels[size_t(v.grid.index(x, 0, 0))] = 3;  // two of four tie with 0
  l.labels[size_t(v.grid.index(3, 1, 0))] = 3;                                  // three of four
  const LabelVolume dl = downsample_labels(l, f);
  EXPECT_EQ(dl.grid.dims, d.grid.dims);
  EXPECT_EQ(dl.labels[size_t(dl.grid.index(0, 0, 0))], 0);
  EXPECT_EQ(dl.labels[size_t(dl.grid.index(1, 0, 0))], 3);
  l.labels[size_t(v.grid.index(3, 1, 0))] = 0;  // now 3 and 0 tie: the smaller label
  EXPECT_EQ(downsample_labels(l, f).labels[size_t(dl.grid.index(1, 0, 0))], 0);
}

TEST(Volume, ResampleIsotropicKeepsTheFieldInMillimetres) {
  Volume v;
  v.grid.dims = {8, 8, 4};
  v.grid.spacing = {1, 1, 2};
  const auto field = [](double x_mm, double y_mm, double z_mm) { return x_mm + 0.5 * y_mm + 3 * z_mm; };
  for (int64_t z = 0; z < 4; ++z)
    for (int64_t y = 0; y < 8; ++y)
      for (int64_t x = 0; x < 8; ++x) v.data.push_back(float(field(x + 0.5, y + 0.5, 2 * (z + 0.5))));
  const Volume r = resample_isotropic(v, 4);
  EXPECT_EQ(r.grid.dims, (std::array<int64_t, 3>{6, 6, 6}));  // 8 mm a side over cbrt(2) mm
  int checked = 0;
  for (int64_t z = 0; z < 6; ++z)
    for (int64_t y = 0; y < 6; ++y)
      for (int64_t x = 0; x < 6; ++x) {
        const double edge = 8.0 / 6.0;  // mm: the box keeps its extent
        const double p[3] = {(x + 0.5) * edge, (y + 0.5) * edge, (z + 0.5) * edge};
        if (p[0] < 0.5 || p[0] > 7.5 || p[1] < 0.5 || p[1] > 7.5 || p[2] < 1 || p[2] > 7) continue;  // clamped
        EXPECT_NEAR(r.data[size_t(r.grid.index(x, y, z))], field(p[0], p[1], p[2]), 1e-4) << x << "," << y << "," << z;
        ++checked;
      }
  EXPECT_GT(checked, 100);
  EXPECT_FLOAT_EQ(r.grid.spacing[0], r.grid.spacing[2]);

  // Fewer than min_side voxels at the mean edge: the edge shrinks so that every side keeps them.
  EXPECT_EQ(resample_isotropic(v, 8).grid.dims, (std::array<int64_t, 3>{8, 8, 8}));
  // Cubic voxels come back unchanged.
  v.grid.spacing = {2, 2, 2};
  const Volume same = resample_isotropic(v, 4);
  EXPECT_EQ(same.grid.dims, v.grid.dims);
  EXPECT_EQ(same.data, v.data);
}

TEST(Volume, Errors) {
  EXPECT_NE(read_volume("/nonexistent/x.nii.gz").error().message.find("x.nii.gz: no such file"), std::string::npos);
  TempDir dir;
  write_text(dir / "junk.nii.gz", "not a nifti file at all");
  auto junk = read_volume(dir / "junk.nii.gz");
  ASSERT_FALSE(junk.ok());
  EXPECT_NE(junk.error().message.find("junk.nii.gz"), std::string::npos);
  write_text(dir / "junk.nrrd", "NRRD0004\ntype: double complex\ndimension: 3\n");
  auto nrrd = read_volume(dir / "junk.nrrd");
  ASSERT_FALSE(nrrd.ok());
  EXPECT_NE(nrrd.error().message.find("junk.nrrd"), std::string::npos);
  write_text(dir / "x.xyz", "?");
  EXPECT_NE(read_volume(dir / "x.xyz").error().message.find("unknown volume format"), std::string::npos);
}

// Images: PGM/PPM written here (OpenImageIO reads PNM) for grey, 16-bit and alpha cases.
TEST(Image, GreyAnd16BitAndRealFiles) {
  TempDir dir;
  {
    std::string pgm = "P5\n2 1\n255\n";
    pgm.push_back(static_cast<char>(0));
    pgm.push_back(static_cast<char>(255));
    write_text(dir / "grey.pgm", pgm);
  }
  auto grey = read_image(dir / "grey.pgm");
  ASSERT_TRUE(grey.ok()) << grey.error().message;
  EXPECT_EQ(grey->width, 2);
  EXPECT_EQ(grey->rgb, (std::vector<float>{0, 0, 0, 1, 1, 1}));
  {
    std::string pgm = "P5\n1 1\n65535\n";
    pgm.push_back(static_cast<char>(0x80));  // big-endian 0x8000
    pgm.push_back(static_cast<char>(0x00));
    write_text(dir / "deep.pgm", pgm);
  }
  auto deep = read_image(dir / "deep.pgm");
  ASSERT_TRUE(deep.ok()) << deep.error().message;
  EXPECT_NEAR(deep->rgb[0], 32768.0f / 65535.0f, 1e-5);

  auto he = read_image(kData + "/colour/cptac_brca_he_wsi_1680x1547.png");
  ASSERT_TRUE(he.ok()) << he.error().message;
  EXPECT_EQ(he->width, 1680);
  EXPECT_EQ(he->height, 1547);
  EXPECT_TRUE(he->mask.empty());
  auto jpg = read_image(kData + "/textures/embark_unsplash_1.jpg");
  ASSERT_TRUE(jpg.ok());
  EXPECT_EQ(jpg->width, 300);
  auto bricks = read_image(kData + "/textures/embark_unsplash_bricks.png", true);
  ASSERT_TRUE(bricks.ok()) << bricks.error().message;
  ASSERT_EQ(bricks->mask.size(), 350u * 350u);
  const auto inside = std::count(bricks->mask.begin(), bricks->mask.end(), 1);
  EXPECT_GT(inside, 0);
  EXPECT_LT(inside, 350 * 350);
  auto no_alpha = read_image(kData + "/textures/embark_unsplash_1.jpg", true);
  ASSERT_FALSE(no_alpha.ok());
  EXPECT_NE(no_alpha.error().message.find("no alpha"), std::string::npos);

  auto mask = read_mask_image(dir / "grey.pgm", 2, 1);
  ASSERT_TRUE(mask.ok());
  EXPECT_EQ(*mask, (std::vector<uint8_t>{0, 1}));
  auto wrong = read_mask_image(dir / "grey.pgm", 3, 1);
  ASSERT_FALSE(wrong.ok());
  EXPECT_NE(wrong.error().message.find("grey.pgm"), std::string::npos);
  EXPECT_FALSE(read_image(dir / "missing.png").ok());
}

}  // namespace
}  // namespace limner

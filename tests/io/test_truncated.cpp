// Truncated inputs: every volume and image reader refuses a file that ends before the bytes its
// header promises, naming the file and the byte counts (got vs expected). Each test writes a small
// synthetic file, cuts it, and reads the cut copy.
#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "limner/volume.h"

namespace fs = std::filesystem;

namespace limner {
namespace {

const std::string kData = LIMNER_TEST_DATA;

class Truncated : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("limner_trunc_" + std::to_string(getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }

  static std::vector<char> read_all(const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  static void write_all(const std::string& p, const std::vector<char>& bytes) {
    std::ofstream out(p, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
  }
  // Copies `from` to `to` without its last `cut` bytes (or keeping only `keep` bytes when cut < 0).
  static void cut_copy(const std::string& from, const std::string& to, int64_t cut) {
    std::vector<char> b = read_all(from);
    ASSERT_GT(int64_t(b.size()), cut);
    b.resize(size_t(int64_t(b.size()) - cut));
    write_all(to, b);
  }
  static std::string gzip(const std::string& raw) {
    std::string out(compressBound(uLong(raw.size())) + 64, '\0');
    z_stream z{};
    EXPECT_EQ(deflateInit2(&z, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY), Z_OK);  // gzip wrapper
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
    z.avail_in = uInt(raw.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
  }
  static Volume noise_volume(std::array<int64_t, 3> dims) {
    Volume v;
    v.grid.dims = dims;
    v.data.resize(size_t(dims[0] * dims[1] * dims[2]));
    uint32_t s = 12345;
    for (float& x : v.data) s = s * 1664525u + 1013904223u, x = float(s >> 24);  // incompressible-ish
    return v;
  }
  // The read fails, and its message names the file and both byte counts.
  template <class R>
  static void expect_truncated(const R& r, const std::string& file, const std::string& got,
                               const std::string& expected) {
    ASSERT_FALSE(r.ok()) << file << " was read as if whole";
    const std::string& m = r.error().message;
    EXPECT_NE(m.find(file), std::string::npos) << m;
    EXPECT_NE(m.find("truncated"), std::string::npos) << m;
    EXPECT_NE(m.find(got), std::string::npos) << m;
    EXPECT_NE(m.find(expected), std::string::npos) << m;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }

  fs::path dir_;
};

TEST_F(Truncated, Nifti) {
  const Volume v = noise_volume({20, 10, 5});  // f32: 4000 bytes after the 352-byte header
  ASSERT_TRUE(write_nifti(path("v.nii"), v).ok());
  ASSERT_EQ(fs::file_size(path("v.nii")), 352u + 4000u);
  cut_copy(path("v.nii"), path("cut.nii"), 1000);
  expect_truncated(read_volume(path("cut.nii")), "cut.nii", "got 3352", "of 4352 bytes");
  expect_truncated(read_labels(path("cut.nii")), "cut.nii", "got 3352", "of 4352 bytes");
}

TEST_F(Truncated, NiftiGzip) {
  const Volume v = noise_volume({40, 30, 20});
  ASSERT_TRUE(write_nifti(path("v.nii.gz"), v).ok());
  // Cut inside the deflate stream, and cut only the gzip trailer (CRC and size: all voxels present).
  cut_copy(path("v.nii.gz"), path("cut.nii.gz"), int64_t(fs::file_size(path("v.nii.gz")) / 2));
  expect_truncated(read_volume(path("cut.nii.gz")), "cut.nii.gz", "got ", "of 96352 bytes");
  cut_copy(path("v.nii.gz"), path("trailer.nii.gz"), 4);
  const auto r = read_volume(path("trailer.nii.gz"));
  ASSERT_FALSE(r.ok()) << "a gzip stream without its end was read as whole";
  EXPECT_NE(r.error().message.find("trailer.nii.gz"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("gzip"), std::string::npos) << r.error().message;
}

TEST_F(Truncated, NrrdDetached) {
  std::vector<char> data(6 * 5 * 4 * 2, 7);
  write_all(path("v.raw"), data);
  std::ofstream(path("v.nhdr")) << "NRRD0004\ntype: short\ndimension: 3\nsizes: 6 5 4\nencoding: raw\n"
                                   "endian: little\ndata file: v.raw\n";
  ASSERT_TRUE(read_volume(path("v.nhdr")).ok());
  cut_copy(path("v.raw"), path("v.raw"), 10);
  expect_truncated(read_volume(path("v.nhdr")), "v.raw", "got 230", "of 240 bytes");
}

TEST_F(Truncated, NrrdGzip) {
  std::string raw(12 * 10 * 8, '\0');
  for (size_t i = 0; i < raw.size(); ++i) raw[i] = char(i * 7);
  const std::string header = "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 12 10 8\nencoding: gzip\n\n";
  const std::string z = gzip(raw), file = header + z;
  write_all(path("v.nrrd"), std::vector<char>(file.begin(), file.end()));
  ASSERT_TRUE(read_volume(path("v.nrrd")).ok());
  cut_copy(path("v.nrrd"), path("cut.nrrd"), int64_t(z.size() / 2));
  expect_truncated(read_volume(path("cut.nrrd")), "cut.nrrd", "got ", "of 960 bytes");
  cut_copy(path("v.nrrd"), path("trailer.nrrd"), 4);
  const auto r = read_volume(path("trailer.nrrd"));
  ASSERT_FALSE(r.ok()) << "a gzip stream without its end was read as whole";
  EXPECT_NE(r.error().message.find("trailer.nrrd"), std::string::npos) << r.error().message;
}

TEST_F(Truncated, RawWithSidecar) {
  write_all(path("v.raw"), std::vector<char>(4 * 4 * 4 * 2 - 6, 1));
  std::ofstream(path("v.raw.json")) << R"({"dims": [4, 4, 4], "type": "uint16"})";
  expect_truncated(read_volume(path("v.raw")), "v.raw", "got 122", "of 128 bytes");
}

TEST_F(Truncated, Vdb) {
  Volume v = noise_volume({16, 12, 8});
  ASSERT_TRUE(write_vdb(path("v.vdb"), v).ok());
  ASSERT_TRUE(read_volume(path("v.vdb")).ok());
  const int64_t size = int64_t(fs::file_size(path("v.vdb")));
  for (int64_t cut : {int64_t(16), size / 2}) {
    cut_copy(path("v.vdb"), path("cut.vdb"), cut);
    const std::string got = "got " + std::to_string(size - cut);
    expect_truncated(read_volume(path("cut.vdb")), "cut.vdb", got, "of " + std::to_string(size) + " bytes");
  }
}

// A PNG written by hand (signature, IHDR, one IDAT, IEND): 8-bit RGB, `w` x `h`.
std::vector<char> png_file(uint32_t w, uint32_t h) {
  auto be32 = [](std::string& s, uint32_t v) {
    for (int i = 3; i >= 0; --i) s.push_back(char((v >> (8 * i)) & 0xff));
  };
  auto chunk = [&](std::string& out, const char* type, const std::string& body) {
    be32(out, uint32_t(body.size()));
    const std::string typed = std::string(type, 4) + body;
    out += typed;
    be32(out, uint32_t(crc32(0, reinterpret_cast<const Bytef*>(typed.data()), uInt(typed.size()))));
  };
  std::string ihdr;
  be32(ihdr, w), be32(ihdr, h);
  ihdr += std::string{8, 2, 0, 0, 0};  // depth 8, RGB, deflate, no filter method, no interlace
  std::string rows;
  uint32_t s = 99;
  for (uint32_t y = 0; y < h; ++y) {
    rows.push_back(0);  // filter: none
    for (uint32_t x = 0; x < 3 * w; ++x) s = s * 1664525u + 1013904223u, rows.push_back(char(s >> 24));
  }
  std::string z(compressBound(uLong(rows.size())), '\0');
  uLongf zlen = uLongf(z.size());
  compress(reinterpret_cast<Bytef*>(z.data()), &zlen, reinterpret_cast<const Bytef*>(rows.data()), uLong(rows.size()));
  z.resize(zlen);
  std::string out = "\x89PNG\r\n\x1a\n";
  chunk(out, "IHDR", ihdr);
  chunk(out, "IDAT", z);
  chunk(out, "IEND", "");
  return {out.begin(), out.end()};
}

TEST_F(Truncated, Png) {
  write_all(path("v.png"), png_file(40, 30));
  ASSERT_TRUE(read_image(path("v.png")).ok());
  const int64_t size = int64_t(fs::file_size(path("v.png")));
  cut_copy(path("v.png"), path("cut.png"), size / 2);
  const auto r = read_image(path("cut.png"));
  ASSERT_FALSE(r.ok()) << "a PNG cut in half was read as if whole";
  EXPECT_NE(r.error().message.find("cut.png"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
}

TEST_F(Truncated, Jpeg) {
  const std::string real = kData + "/textures/embark_unsplash_1.jpg";
  if (!fs::exists(real)) GTEST_SKIP() << real << " is not beside the checkout";
  const int64_t size = int64_t(fs::file_size(real));
  cut_copy(real, path("cut.jpg"), size / 2);
  const auto r = read_image(path("cut.jpg"));
  ASSERT_FALSE(r.ok()) << "a JPEG cut in half was read as if whole";
  EXPECT_NE(r.error().message.find("cut.jpg"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("truncated"), std::string::npos) << r.error().message;
}

}  // namespace
}  // namespace limner

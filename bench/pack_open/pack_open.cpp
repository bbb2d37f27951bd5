// Prints: time to open + validate the table of a 1 GiB and a 1 MiB pack (median), xxHash64
// throughput, and zstd level-9 ratio and decode throughput on a real CT volume.
//   pack_open [VOLUME.nii.gz] [SCRATCH_DIR]
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "limner/pack.h"

using namespace limner;
using Clock = std::chrono::steady_clock;

namespace {

double median_seconds(int repeats, const std::function<void()>& f) {
  std::vector<double> t;
  for (int i = 0; i < repeats; ++i) {
    const auto a = Clock::now();
    f();
    t.push_back(std::chrono::duration<double>(Clock::now() - a).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

void die(const std::string& what) {
  std::fprintf(stderr, "pack_open: %s\n", what.c_str());
  std::exit(1);
}

// A pack with one u8 volume section of `bytes` zeros, written streaming (sparse on disk) + META.
void make_pack(const std::string& path, uint64_t bytes) {
  auto w = PackStreamWriter::create(path);
  if (!w) die(w.error().message);
  const uint32_t edge = uint32_t(std::cbrt(double(bytes)) + 0.5);
  SectionShape s;
  s.element_type = pack::kElemU8;
  s.rank = 3;
  s.dims[0] = s.dims[1] = s.dims[2] = edge;
  const uint64_t n = uint64_t(edge) * edge * edge;
  if (Status st = w->begin(pack::kKindVolume, 0, s, n); !st) die(st.error().message);
  std::vector<std::byte> chunk(std::min<uint64_t>(n, 16u << 20));
  for (uint64_t done = 0; done < n; done += chunk.size()) {
    const size_t k = size_t(std::min<uint64_t>(chunk.size(), n - done));
    if (Status st = w->append({chunk.data(), k}); !st) die(st.error().message);
  }
  if (Status st = w->end(); !st) die(st.error().message);
  if (Status st = w->add(pack::kKindMeta, 0, SectionShape{}, std::as_bytes(std::span("{\"bench\":true}", 14))); !st)
    die(st.error().message);
  if (Status st = w->commit(); !st) die(st.error().message);
}

void bench_open(const std::string& path, const char* label) {
  const double s = median_seconds(501, [&] {
    auto r = PackReader::open(path);
    if (!r) die(r.error().message);
  });
  std::printf("  open + validate header/table, %-8s pack: %8.1f us (median of 501)\n", label, s * 1e6);
}

// Reads a NIfTI-1 .nii.gz: returns the voxel bytes and the dims.
std::vector<std::byte> read_nifti(const std::string& path, uint32_t dims[3]) {
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) die("cannot open " + path);
  std::vector<std::byte> all;
  std::vector<char> buf(1 << 20);
  int n;
  while ((n = gzread(f, buf.data(), unsigned(buf.size()))) > 0)
    all.insert(all.end(), reinterpret_cast<std::byte*>(buf.data()), reinterpret_cast<std::byte*>(buf.data()) + n);
  gzclose(f);
  if (all.size() < 352) die(path + ": too short for NIfTI-1");
  int16_t dim[8], bitpix;
  float vox_offset;
  std::memcpy(dim, all.data() + 40, sizeof(dim));
  std::memcpy(&bitpix, all.data() + 72, 2);
  std::memcpy(&vox_offset, all.data() + 108, 4);
  const uint64_t bytes = uint64_t(dim[1]) * dim[2] * dim[3] * uint64_t(bitpix / 8);
  const auto off = uint64_t(vox_offset);
  if (bitpix != 8 || off > all.size() || bytes > all.size() - off) die(path + ": expected u8 voxels");
  for (int i = 0; i < 3; ++i) dims[i] = uint32_t(dim[i + 1]);
  return {all.begin() + long(off), all.begin() + long(off + bytes)};
}

}  // namespace

int main(int argc, char** argv) {
  const std::string volume =
      argc > 1 ? argv[1] : std::string(LIMNER_SHARED_DATA) + "/volumes/bonsai_ct_256x256x256_u8.nii.gz";
  const std::filesystem::path dir =
      argc > 2 ? std::filesystem::path(argv[2]) : std::filesystem::temp_directory_path() / "limner_pack_open";
  std::filesystem::create_directories(dir);
  const std::string big = (dir / "big_1GiB.limner").string(), small = (dir / "small_1MiB.limner").string();

  std::printf("pack_open\n");
  const double make_s = median_seconds(1, [&] { make_pack(big, 1ull << 30); });
  make_pack(small, 1ull << 20);
  std::printf("  wrote the 1 GiB pack streaming (sparse) in %.2f s\n", make_s);
  bench_open(small, "1 MiB");
  bench_open(big, "1 GiB");

  {  // xxHash64 over an in-memory buffer (memory speed) and over the mapped 1 GiB section.
    std::vector<uint64_t> buf((256u << 20) / 8);
    uint64_t x = 88172645463325252ull;
    for (auto& v : buf) v = (x ^= x << 13, x ^= x >> 7, x ^= x << 17);
    uint64_t sink = 0;
    const double s = median_seconds(7, [&] { sink += xxhash64(buf.data(), buf.size() * 8); });
    std::printf("  xxHash64, 256 MiB in memory:              %6.2f GB/s (one core, median of 7) [%llx]\n",
                double(buf.size() * 8) / s / 1e9, static_cast<unsigned long long>(sink & 0xF));
    auto r = PackReader::open(big);
    if (!r) die(r.error().message);
    const pack::SectionEntry* e = r->find(pack::kKindVolume);
    const double v = median_seconds(3, [&] {
      if (Status st = r->verify(*e); !st) die(st.error().message);
    });
    std::printf("  verify() of the mapped 1 GiB section:     %6.2f GB/s (%.3f s; sparse file, page faults included)\n",
                double(e->stored_size) / v / 1e9, v);
  }

  {  // zstd level 9 on a real CT volume.
    uint32_t dims[3];
    const std::vector<std::byte> voxels = read_nifti(volume, dims);
    PackWriter w(WriterOptions{.zstd_level = 9});
    SectionShape s;
    s.element_type = pack::kElemU8;
    s.rank = 3;
    for (int i = 0; i < 3; ++i) s.dims[i] = dims[i];
    uint8_t hi = 0;
    for (std::byte b : voxels) hi = std::max(hi, std::to_integer<uint8_t>(b));
    s.value_range[1] = hi;
    const auto c0 = Clock::now();
    if (Status st = w.add(pack::kKindVolume, 0, s, voxels, pack::kCodecZstd); !st) die(st.error().message);
    const double compress_s = std::chrono::duration<double>(Clock::now() - c0).count();
    const std::vector<std::byte> file = w.finish_memory();
    auto r = PackReader::open_memory(file);
    if (!r) die(r.error().message);
    const pack::SectionEntry* e = r->find(pack::kKindVolume);
    const double d = median_seconds(9, [&] {
      auto data = r->read(*e);
      if (!data || data->size() != voxels.size()) die("decode failed");
    });
    std::printf("  zstd -9 on %s (%ux%ux%u u8, %.1f MiB):\n", std::filesystem::path(volume).filename().c_str(), dims[0],
                dims[1], dims[2], double(voxels.size()) / (1 << 20));
    std::printf(
        "    ratio %.2f (%llu -> %llu bytes), compress %.2f s, read() decode %.2f GB/s (%.1f ms, median of 9)\n",
        double(e->raw_size) / double(e->stored_size), static_cast<unsigned long long>(e->raw_size),
        static_cast<unsigned long long>(e->stored_size), compress_s, double(e->raw_size) / d / 1e9, d * 1e3);
  }
  if (!std::getenv("PACK_OPEN_KEEP")) {
    std::filesystem::remove(big);
    std::filesystem::remove(small);
  }
  return 0;
}

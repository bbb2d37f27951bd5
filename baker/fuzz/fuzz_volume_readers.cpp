// libFuzzer target: the volume readers (NIfTI, gzip NIfTI, NRRD, raw with its JSON sidecar) on
// any bytes. The first byte picks the format; for raw, the input is "<sidecar JSON>\0<voxels>".
// The readers take paths, so each input is written to a private temporary folder first.
// Whatever the input, read_volume and read_labels return values: no crash, no UB, no hang.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "limner/volume.h"

namespace {

namespace fs = std::filesystem;

const fs::path& folder() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("limner_fuzz_volumes_" + std::to_string(getpid()));
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

void write(const fs::path& p, const uint8_t* data, size_t size) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
}

void read_both(const fs::path& p) {
  (void)limner::read_volume(p.string());
  (void)limner::read_labels(p.string());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  const uint8_t format = data[0] % 4;
  ++data, --size;
  const fs::path& dir = folder();
  switch (format) {
    case 0: write(dir / "v.nii", data, size), read_both(dir / "v.nii"); break;
    case 1: write(dir / "v.nii.gz", data, size), read_both(dir / "v.nii.gz"); break;
    case 2:
      // Attached data, or detached into "d.raw" (a seed names it in "data file: d.raw").
      write(dir / "v.nrrd", data, size), write(dir / "d.raw", data, size / 2), read_both(dir / "v.nrrd");
      break;
    case 3: {
      const auto* nul = static_cast<const uint8_t*>(std::memchr(data, 0, size));
      const size_t json = nul ? size_t(nul - data) : size;
      write(dir / "v.raw.json", data, json);
      write(dir / "v.raw", data + json + (nul ? 1 : 0), size - json - (nul ? 1 : 0));
      read_both(dir / "v.raw");
      break;
    }
  }
  return 0;
}

// Colour transfer benchmark on real data: throughput of fit and transfer, and how close the
// result's colour distribution comes to the example's (sliced Wasserstein-1 in l-alpha-beta,
// 64 fixed Fibonacci-sphere directions) for the cluster method, the Reinhard baseline and the
// identity (the source shown as grey, no transfer).
// Usage: color_transfer [shared-data-dir]
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "limner/color_transfer.h"
#include "limner/volume.h"

using namespace limner;

namespace {

struct Source {
  std::string name;
  Volume volume;
  std::vector<uint8_t> region;
};

std::vector<float> region_rgb(const Volume& rgb, const std::vector<uint8_t>& region) {
  std::vector<float> out;
  const int64_t n = rgb.grid.voxel_count();
  for (int64_t i = 0; i < n; ++i)
    if (region.empty() || region[i]) out.insert(out.end(), &rgb.data[i * 3], &rgb.data[i * 3 + 3]);
  return out;
}

std::vector<float> identity_rgb(const Source& s) {
  float lo = 1e30f, hi = -1e30f;
  const int64_t n = s.volume.grid.voxel_count();
  for (int64_t i = 0; i < n; ++i)
    if (s.region.empty() || s.region[i]) lo = std::min(lo, s.volume.data[i]), hi = std::max(hi, s.volume.data[i]);
  std::vector<float> out;
  for (int64_t i = 0; i < n; ++i)
    if (s.region.empty() || s.region[i]) {
      const float c = hi > lo ? (s.volume.data[i] - lo) / (hi - lo) : 0.5f;
      out.insert(out.end(), {c, c, c});
    }
  return out;
}

std::vector<float> example_rgb(const Image& image) {
  std::vector<float> out;
  for (size_t p = 0; p < image.rgb.size() / 3; ++p)
    if (image.mask.empty() || image.mask[p]) out.insert(out.end(), &image.rgb[p * 3], &image.rgb[p * 3 + 3]);
  return out;
}

// MRI inside the Seg3D brain mask; the mask is flipped in x and y against the MRI (PROVENANCE).
bool load_brain(const std::string& data, Source& s) {
  auto mr = read_volume(data + "/segmented/seg3d_head_mr_160x232x160.nii.gz");
  auto brain = read_labels(data + "/segmented/seg3d_head_mask_Brain.nrrd");
  if (!mr || !brain) return false;
  const auto& g = mr->grid;
  Box box{{g.dims[0], g.dims[1], g.dims[2]}, {0, 0, 0}};
  std::array<int64_t, 3> hi{-1, -1, -1};
  auto in_brain = [&](int64_t x, int64_t y, int64_t z) {
    return brain->labels[brain->grid.index(g.dims[0] - 1 - x, g.dims[1] - 1 - y, z)] != 0;
  };
  for (int64_t z = 0; z < g.dims[2]; ++z)
    for (int64_t y = 0; y < g.dims[1]; ++y)
      for (int64_t x = 0; x < g.dims[0]; ++x)
        if (in_brain(x, y, z)) {
          const int64_t p[3] = {x, y, z};
          for (int a = 0; a < 3; ++a) box.origin[a] = std::min(box.origin[a], p[a]), hi[a] = std::max(hi[a], p[a]);
        }
  for (int a = 0; a < 3; ++a) box.size[a] = hi[a] - box.origin[a] + 1;
  s.name = "seg3d MR, brain mask";
  s.volume = crop(*mr, box);
  s.region.resize(box.voxel_count());
  for (int64_t z = 0; z < box.size[2]; ++z)
    for (int64_t y = 0; y < box.size[1]; ++y)
      for (int64_t x = 0; x < box.size[0]; ++x)
        s.region[s.volume.grid.index(x, y, z)] = in_brain(box.origin[0] + x, box.origin[1] + y, box.origin[2] + z);
  return true;
}

bool load_whole(const std::string& path, const std::string& name, Source& s) {
  auto v = read_volume(path);
  if (!v) return false;
  s.name = name;
  s.volume = std::move(*v);
  return true;
}

struct Rate {
  double wall = 0;  // voxels per wall-clock second
  double cpu2 = 0;  // voxels per (process CPU seconds / 2): what 2 unshared cores would do
};

Rate rate_of(const Source& s, const TransferReport& report) {
  const double n = static_cast<double>(s.volume.grid.voxel_count());
  return {n / report.transfer_seconds, n / (report.transfer_cpu_seconds / 2.0)};
}

Rate best_transfer_rate(const Source& s, const Image& example, TransferOptions options, int repeats) {
  Rate best;
  for (int r = 0; r < repeats; ++r) {
    TransferReport report;
    auto out = transfer_colors(s.volume, s.region, example, options, &report);
    if (!out) return best;
    const Rate rate = rate_of(s, report);
    best.wall = std::max(best.wall, rate.wall);
    best.cpu2 = std::max(best.cpu2, rate.cpu2);
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string data = argc > 1 ? argv[1] : LIMNER_SHARED_DATA;
  std::printf("threads: %d\n", tbb::info::default_concurrency());
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {  // timings on a shared machine: say how busy it was
    char line[128] = {0};
    if (std::fgets(line, sizeof line, f)) std::printf("load average at start: %s", line);
    std::fclose(f);
  }
  std::vector<Source> sources(3);
  if (!load_brain(data, sources[0]) ||
      !load_whole(data + "/segmented/totalseg_abdomen_ct_122x101x30_i16.nii.gz", "TotalSeg abdomen CT, whole", sources[1]) ||
      !load_whole("/usr/share/mricron/templates/ch2.nii.gz", "Colin27 ch2 MRI, whole", sources[2])) {
    std::fprintf(stderr, "color_transfer: cannot read the source volumes under %s\n", data.c_str());
    return 1;
  }
  struct Example { std::string name; Image image; };
  std::vector<Example> examples;
  for (const char* file : {"colour/cptac_brca_he_wsi_1680x1547.png", "textures/embark_unsplash_3.jpg"}) {
    auto image = read_image(data + "/" + file);
    if (!image) {
      std::fprintf(stderr, "color_transfer: %s\n", image.error().message.c_str());
      return 1;
    }
    examples.push_back({file, std::move(*image)});
  }
  // The H&E slide overview is mostly white glass (and some black padding): its example region is
  // the tissue, every pixel that is neither near-white (all channels > 0.85) nor near-black.
  {
    Image& he = examples[0].image;
    he.mask.resize(static_cast<size_t>(he.width) * he.height);
    size_t inside = 0;
    for (size_t p = 0; p < he.mask.size(); ++p) {
      const float* c = &he.rgb[p * 3];
      const float lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
      he.mask[p] = lo < 0.85f && hi > 0.05f;
      inside += he.mask[p];
    }
    examples[0].name += " (tissue mask)";
    std::printf("H&E tissue mask: %.1f%% of the slide\n", 100.0 * inside / he.mask.size());
  }

  std::printf("\nSW = sliced Wasserstein-1 in l-alpha-beta, 64 directions; SWs = the same with every channel\n"
              "divided by the example's standard deviation in it (raw l-alpha-beta is dominated by l).\n");
  std::printf("\n| source | example | region voxels | Ne | Ns | fit Mvox/s | transfer Mvox/s table: wall / 2-core CPU | direct: wall / 2-core CPU "
              "| SW / SWs clusters p=8 | SWs p=2 | SWs p=4 | SWs p=16 | SW / SWs reinhard | SW / SWs identity |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  auto sw_pair = [](const std::vector<float>& a, const std::vector<float>& b, double* raw, double* standard) {
    *raw = sliced_wasserstein_lab(a, b);
    *standard = sliced_wasserstein_lab(a, b, 64, 100000, true);
  };
  for (const Source& s : sources) {
    for (const Example& e : examples) {
      const std::vector<float> target = example_rgb(e.image);
      TransferOptions options;  // defaults: threshold 0.05, p = 8
      TransferReport report;
      auto clusters = transfer_colors(s.volume, s.region, e.image, options, &report);
      if (!clusters) {
        std::fprintf(stderr, "color_transfer: %s\n", clusters.error().message.c_str());
        return 1;
      }
      const double fit_rate = report.region_voxels / report.fit_seconds;
      Rate table_rate = best_transfer_rate(s, e.image, options, 1);
      table_rate.wall = std::max(table_rate.wall, rate_of(s, report).wall);
      table_rate.cpu2 = std::max(table_rate.cpu2, rate_of(s, report).cpu2);
      TransferOptions direct = options;
      direct.scalar_lookup_table = false;
      const Rate direct_rate = best_transfer_rate(s, e.image, direct, 1);
      double sw = 0, sws = 0, unused = 0, sws_power[3] = {-1, -1, -1};
      sw_pair(target, region_rgb(*clusters, s.region), &sw, &sws);
      const float powers[3] = {2, 4, 16};
      for (int p = 0; p < 3; ++p) {
        TransferOptions o = options;
        o.weight_power = powers[p];
        auto r = transfer_colors(s.volume, s.region, e.image, o);
        if (r) sws_power[p] = sliced_wasserstein_lab(target, region_rgb(*r, s.region), 64, 100000, true);
      }
      (void)unused;
      TransferOptions rein = options;
      rein.method = TransferOptions::Method::reinhard;
      auto baseline = transfer_colors(s.volume, s.region, e.image, rein);
      double sw_r = -1, sws_r = -1, sw_i = 0, sws_i = 0;
      if (baseline) sw_pair(target, region_rgb(*baseline, s.region), &sw_r, &sws_r);
      sw_pair(target, identity_rgb(s), &sw_i, &sws_i);
      std::printf("| %s | %s | %lld | %zu | %zu | %.2f | %.1f / %.1f | %.1f / %.1f | %.4f / %.3f | %.3f | %.3f | %.3f | %.4f / %.3f | %.4f / %.3f |\n",
                  s.name.c_str(), e.name.c_str(), static_cast<long long>(report.region_voxels),
                  report.example.clusters.size(), report.source.clusters.size(), fit_rate / 1e6, table_rate.wall / 1e6,
                  table_rate.cpu2 / 1e6, direct_rate.wall / 1e6, direct_rate.cpu2 / 1e6, sw, sws, sws_power[0], sws_power[1], sws_power[2], sw_r, sws_r, sw_i, sws_i);
      std::fflush(stdout);
    }
  }

  // No honest colour source volume is in the shared data; for the colour path's throughput only,
  // recolour an RGB result (the first transfer's output) again.
  {
    const Source& s = sources[2];
    auto rgb = transfer_colors(s.volume, s.region, examples[0].image, TransferOptions{});
    if (rgb) {
      Source colour{"Colin27 recoloured (RGB)", std::move(*rgb), {}};
      const Rate rate = best_transfer_rate(colour, examples[1].image, TransferOptions{}, 2);
      std::printf("\ncolour-source path (timing only): %.1f Mvoxel/s wall, %.1f Mvoxel/s 2-core CPU, over %lld voxels\n",
                  rate.wall / 1e6, rate.cpu2 / 1e6,
                  static_cast<long long>(colour.volume.grid.voxel_count()));
    }
  }
  return 0;
}

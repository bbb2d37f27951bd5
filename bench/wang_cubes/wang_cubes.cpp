// Wang cube benchmark: synthesis time of 16 cubes of 16^3 and 32^3 per edge mode, face and edge
// seam ratios of each mode and of the naive baseline, composition throughput, on real samples.
// Usage: wang_cubes [--quick]   (--quick: 16^3 only, one sample)
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "limner/color_transfer.h"
#include "limner/cubes.h"
#include "limner/volume.h"

using namespace limner;

namespace {

struct Sample {
  std::string name;
  Volume volume;
};

double cpu_s() { return double(std::clock()) / CLOCKS_PER_SEC; }

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

// The box of edge `size` (origins on an 8-voxel grid) holding the most "inside" voxels, so the
// sample is texture rather than background. inside(i) says whether voxel i counts.
template <class Inside>
Box best_box(const VolumeGrid& g, int64_t size, Inside inside) {
  const int64_t step = 8;
  int64_t n[3];
  for (int a = 0; a < 3; ++a) n[a] = g.dims[size_t(a)] / step;
  std::vector<int64_t> coarse(size_t(n[0] * n[1] * n[2]), 0);
  for (int64_t z = 0; z < n[2] * step; ++z)
    for (int64_t y = 0; y < n[1] * step; ++y)
      for (int64_t x = 0; x < n[0] * step; ++x)
        if (inside(g.index(x, y, z))) ++coarse[size_t(((z / step) * n[1] + y / step) * n[0] + x / step)];
  const int64_t k = size / step;
  Box best{{0, 0, 0}, {size, size, size}};
  int64_t best_count = -1;
  for (int64_t z = 0; z + k <= n[2]; ++z)
    for (int64_t y = 0; y + k <= n[1]; ++y)
      for (int64_t x = 0; x + k <= n[0]; ++x) {
        int64_t c = 0;
        for (int64_t dz = 0; dz < k; ++dz)
          for (int64_t dy = 0; dy < k; ++dy)
            for (int64_t dx = 0; dx < k; ++dx) c += coarse[size_t(((z + dz) * n[1] + y + dy) * n[0] + x + dx)];
        if (c > best_count) {
          best_count = c;
          best.origin = {x * step, y * step, z * step};
        }
      }
  return best;
}

std::string box_text(const Box& b) {
  return std::to_string(b.origin[0]) + "," + std::to_string(b.origin[1]) + "," + std::to_string(b.origin[2]) + " " +
         std::to_string(b.size[0]) + "^3";
}

// Loads a volume and keeps the box of `size` with the most voxels above 25% of the value range.
bool load(const std::string& rel, int64_t size, const std::string& name, std::vector<Sample>& out) {
  const std::string path = std::string(LIMNER_SHARED_DATA) + "/" + rel;
  auto v = read_volume(path);
  if (!v) {
    std::printf("skip %s: %s\n", name.c_str(), v.error().message.c_str());
    return false;
  }
  auto [lo, hi] = std::minmax_element(v->data.begin(), v->data.end());
  const float cut = *lo + 0.25f * (*hi - *lo);
  const Box box = best_box(v->grid, size, [&](int64_t i) { return v->data[size_t(i)] > cut; });
  out.push_back({name + " (box " + box_text(box) + ")", crop(*v, box)});
  return true;
}

// Composes a texture of cells^3 cubes at one voxel per texel and probes it where defects hide.
struct Probed {
  TextureProbe probe;
  double interior = 0, roughness = 0;
};
Probed probe_set(const CubeSet& set, const Volume& sample, int cells, uint64_t seed) {
  auto tiling = make_tiling({uint32_t(cells), uint32_t(cells), uint32_t(cells)}, uint32_t(set.colours), seed);
  const int64_t n = int64_t(cells) * set.cube_size;
  auto tex = compose(set, *tiling, {n, n, n}, float(set.cube_size));
  Probed p;
  p.probe = probe_texture(*tex, set.cube_size);
  p.interior = interior_correlation(set);
  p.roughness = mean_neighbour_difference(*tex) / mean_neighbour_difference(sample);
  return p;
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  std::printf("wang_cubes: %d threads\n", tbb::info::default_concurrency());
  std::vector<Sample> samples;
  load("volumes/engine_ct_256x256x128_u8.nii.gz", 64, "engine CT", samples);
  if (!quick) {
    load("volumes/bonsai_ct_256x256x256_u8.nii.gz", 64, "bonsai CT", samples);
    // Head MRI: the 64^3 box most inside the brain mask (mask[i,j,k] = MR[159-i, 231-j, k]).
    auto mr = read_volume(std::string(LIMNER_SHARED_DATA) + "/segmented/seg3d_head_mr_160x232x160.nii.gz");
    auto brain = read_labels(std::string(LIMNER_SHARED_DATA) + "/segmented/seg3d_head_mask_Brain.nrrd");
    if (mr && brain && brain->grid.dims == mr->grid.dims) {
      const VolumeGrid& g = mr->grid;
      const Box box = best_box(g, 64, [&](int64_t i) {
        const int64_t x = i % g.dims[0], y = (i / g.dims[0]) % g.dims[1], z = i / (g.dims[0] * g.dims[1]);
        return brain->labels[size_t(brain->grid.index(g.dims[0] - 1 - x, g.dims[1] - 1 - y, z))] != 0;
      });
      samples.push_back({"head MRI, inside the brain (box " + box_text(box) + ")", crop(*mr, box)});
    } else {
      std::printf("skip head MRI: %s\n", !mr      ? mr.error().message.c_str()
                                         : !brain ? brain.error().message.c_str()
                                                  : "grids differ");
    }
    // A colour sample: the head MRI box recoloured from the H&E slide by the colour transfer.
    if (samples.size() == 3) {
      auto example = read_image(std::string(LIMNER_SHARED_DATA) + "/colour/cptac_brca_he_wsi_1680x1547.png");
      if (example) {
        TransferOptions to;
        auto rgb = transfer_colors(samples[2].volume, {}, *example, to);
        if (rgb)
          samples.push_back({"same MRI box recoloured from the H&E slide (RGB)", std::move(*rgb)});
        else
          std::printf("skip colour sample: %s\n", rgb.error().message.c_str());
      } else {
        std::printf("skip colour sample: %s\n", example.error().message.c_str());
      }
    }
  }
  if (samples.empty()) return 1;

  // Every row on the same run: the method (edge volumes, 2 and 3 colours per axis), the paper's
  // alternative (edge factor), face volumes only, and random sample blocks (no quilting).
  struct Row {
    const char* name;
    EdgeMode mode;
    int colours;
    int size;
    bool fuse;
  };
  const Row rows[] = {
      {"volumes", EdgeMode::volumes, 2, 16, true}, {"volumes, cuts only", EdgeMode::volumes, 2, 16, false},
      {"volumes", EdgeMode::volumes, 3, 16, true}, {"factor", EdgeMode::factor, 2, 16, true},
      {"none", EdgeMode::none, 2, 16, true},       {"volumes", EdgeMode::volumes, 2, 32, true}};
  std::printf(
      "\nSeams at every offset 0..C-1 (worst), autocorrelation excess over the sample's at lags C and 2C (largest"
      " axis), mean pairwise correlation of cube interiors, roughness (texture / sample neighbour difference).\n"
      "Targets: seams <= 1.10, excess <= 0.25, interior <= 0.1, roughness 0.8 to 1.25.\n");
  std::printf(
      "\n| sample | C | k | mode | synthesis s (wall) | CPU s | worst face | worst edge | AC excess C | AC excess 2C |"
      " interior corr. | roughness | rounds | over threshold |\n");
  std::printf("|---|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Sample& s : samples) {
    const double sample_ac[2][2] = {{autocorrelation(s.volume, 16), autocorrelation(s.volume, 32)},
                                    {autocorrelation(s.volume, 32), autocorrelation(s.volume, 64)}};
    for (const Row& row : rows) {
      if (quick && row.size == 32) continue;
      CubeSynthesisOptions o;
      o.cube_size = row.size;
      o.seed = 1;
      o.edges = row.mode;
      o.colours = row.colours;
      o.fuse_seams = row.fuse;
      CubeReport rep;
      const double t0 = now_s(), c0 = cpu_s();
      auto set = synthesize_cubes(s.volume, o, &rep);
      const double t = now_s() - t0, ct = cpu_s() - c0;
      if (!set) {
        std::printf("| %s | %d | %d | %s | error: %s |\n", s.name.c_str(), row.size, row.colours, row.name,
                    set.error().message.c_str());
        continue;
      }
      const Probed p = probe_set(*set, s.volume, row.size == 16 ? 8 : 5, 3);
      const auto& ac = sample_ac[row.size == 16 ? 0 : 1];
      std::printf("| %s | %d | %d | %s | %.3f | %.3f | %.2f | %.2f | %+.2f | %+.2f | %.3f | %.2f | %d | %d |\n",
                  s.name.c_str(), row.size, row.colours, row.name, t, ct, p.probe.worst_face, p.probe.worst_edge,
                  p.probe.autocorrelation_c - ac[0], p.probe.autocorrelation_2c - ac[1], p.interior, p.roughness,
                  rep.rounds, rep.cubes_over_threshold);
      std::fflush(stdout);
    }
    auto naive = naive_cubes(s.volume, 16, 2, 7);
    if (naive) {
      const Probed p = probe_set(*naive, s.volume, 8, 3);
      std::printf(
          "| %s | 16 | 2 | naive (random blocks) | - | - | %.2f | %.2f | %+.2f | %+.2f | %.3f | %.2f | - | - |\n",
          s.name.c_str(), p.probe.worst_face, p.probe.worst_edge, p.probe.autocorrelation_c - sample_ac[0][0],
          p.probe.autocorrelation_2c - sample_ac[0][1], p.interior, p.roughness);
    }
  }

  // Composition throughput: 256x256x128 from 16 cubes of 16^3 (render scale 16) and scale 24.
  auto set = synthesize_cubes(samples[0].volume, CubeSynthesisOptions{});
  std::printf("\n| composition | size | wall s (best of 5) | CPU s | voxels/s (wall) |\n|---|---|---:|---:|---:|\n");
  for (float scale : {16.0f, 24.0f}) {
    auto tiling = tiling_for({256, 256, 128}, scale, 2, 5);
    double best = 1e9, best_cpu = 1e9;
    for (int i = 0; i < 5; ++i) {
      const double t0 = now_s(), c0 = cpu_s();
      auto tex = compose(*set, *tiling, {256, 256, 128}, scale);
      best = std::min(best, now_s() - t0);
      best_cpu = std::min(best_cpu, cpu_s() - c0);
      if (!tex) return 1;
    }
    std::printf("| scalar, render scale %.0f%s, fresh output | 256x256x128 | %.4f | %.4f | %.3g |\n", double(scale),
                scale == 16.0f ? " (exact copy)" : " (trilinear)", best, best_cpu, 256.0 * 256 * 128 / best);
    Volume reused;
    best = best_cpu = 1e9;
    for (int i = 0; i < 6; ++i) {
      const double t0 = now_s(), c0 = cpu_s();
      if (!compose_into(*set, *tiling, {256, 256, 128}, scale, reused)) return 1;
      if (i == 0) continue;  // the first call allocates
      best = std::min(best, now_s() - t0);
      best_cpu = std::min(best_cpu, cpu_s() - c0);
    }
    std::printf("| scalar, render scale %.0f%s, reused output | 256x256x128 | %.4f | %.4f | %.3g |\n", double(scale),
                scale == 16.0f ? " (exact copy)" : " (trilinear)", best, best_cpu, 256.0 * 256 * 128 / best);
  }
  if (samples.back().volume.channels == 3) {
    auto rgb = synthesize_cubes(samples.back().volume, CubeSynthesisOptions{});
    auto tiling = tiling_for({256, 256, 128}, 16.0f, 2, 5);
    double best = 1e9, best_cpu = 1e9;
    for (int i = 0; i < 5; ++i) {
      const double t0 = now_s(), c0 = cpu_s();
      auto tex = compose(*rgb, *tiling, {256, 256, 128}, 16.0f);
      best = std::min(best, now_s() - t0);
      best_cpu = std::min(best_cpu, cpu_s() - c0);
    }
    std::printf("| RGB, render scale 16 (exact copy), fresh output | 256x256x128 | %.4f | %.4f | %.3g |\n", best,
                best_cpu, 256.0 * 256 * 128 / best);
    Volume reused;
    best = best_cpu = 1e9;
    for (int i = 0; i < 6; ++i) {
      const double t0 = now_s(), c0 = cpu_s();
      if (!compose_into(*rgb, *tiling, {256, 256, 128}, 16.0f, reused)) return 1;
      if (i == 0) continue;
      best = std::min(best, now_s() - t0);
      best_cpu = std::min(best_cpu, cpu_s() - c0);
    }
    std::printf("| RGB, render scale 16 (exact copy), reused output | 256x256x128 | %.4f | %.4f | %.3g |\n", best,
                best_cpu, 256.0 * 256 * 128 / best);
  }
  return 0;
}

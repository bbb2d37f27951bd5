// Colour transfer benchmark on real, unseen pairs: how close the result's colour distribution
// comes to the example's, as the raw sliced Wasserstein-1 distance in l-alpha-beta (64 fixed
// directions), for the identity (the source shown as grey), Reinhard's global transfer (the
// baseline) and the cluster method, all on the same run; the ratio clusters / Reinhard is the
// figure with targets (<= 0.6 on every pair, <= 0.5 on at least half). The old method (box-filter
// shrinking, plain Eq. 2/3 blend) runs beside it. Then the throughput of fit and transfer.
// Usage: color_transfer [shared-data-dir]
#include <tbb/info.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "limner/color_transfer.h"
#include "limner/volume.h"

using namespace limner;

namespace {

constexpr int kExamplePixels = 65536;  // the bake's default settings.example_pixels

struct Source {
  std::string name;
  Volume volume;
  std::vector<uint8_t> region;
};

struct Example {
  std::string name;
  Image full;    // as read, with its region mask: the target distribution
  Image shrunk;  // shrink_example, as the bake does
  Image boxed;   // the old bake shrinking (box filter), for the old-method column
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

// Per-channel standard deviation in l-alpha-beta of RGB samples.
std::array<double, 3> lab_sigma(const std::vector<float>& rgb) {
  std::array<double, 3> s{}, s2{};
  const size_t n = rgb.size() / 3;
  for (size_t i = 0; i < n; ++i) {
    const Lab c = rgb_to_lab({rgb[i * 3], rgb[i * 3 + 1], rgb[i * 3 + 2]});
    for (int j = 0; j < 3; ++j) s[j] += c[j], s2[j] += double(c[j]) * c[j];
  }
  std::array<double, 3> sd{};
  for (int j = 0; j < 3; ++j) sd[j] = std::sqrt(std::max(0.0, s2[j] / n - (s[j] / n) * (s[j] / n)));
  return sd;
}

// The bake's example shrinking before this issue: box filter by an integer factor, mask by majority.
Image box_shrink(const Image& img, int max_pixels) {
  const int f = example_shrink_factor(img.width, img.height, max_pixels);
  if (f <= 1) return img;
  Image s;
  s.width = img.width / f, s.height = img.height / f;
  s.rgb.assign(size_t(s.width) * size_t(s.height) * 3, 0.f);
  if (!img.mask.empty()) s.mask.assign(size_t(s.width) * size_t(s.height), 0);
  for (int y = 0; y < s.height; ++y)
    for (int x = 0; x < s.width; ++x) {
      float acc[3] = {0, 0, 0};
      int inside = 0;
      for (int dy = 0; dy < f; ++dy)
        for (int dx = 0; dx < f; ++dx) {
          const size_t i = size_t(y * f + dy) * size_t(img.width) + size_t(x * f + dx);
          for (int c = 0; c < 3; ++c) acc[c] += img.rgb[3 * i + size_t(c)];
          if (!img.mask.empty()) inside += img.mask[i] != 0;
        }
      const size_t o = size_t(y) * size_t(s.width) + size_t(x);
      for (int c = 0; c < 3; ++c) s.rgb[3 * o + size_t(c)] = acc[c] / float(f * f);
      if (!img.mask.empty()) s.mask[o] = uint8_t(2 * inside > f * f);
    }
  return s;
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
  s.name = "Seg3D head MR, brain mask";
  s.volume = crop(*mr, box);
  s.region.resize(box.voxel_count());
  for (int64_t z = 0; z < box.size[2]; ++z)
    for (int64_t y = 0; y < box.size[1]; ++y)
      for (int64_t x = 0; x < box.size[0]; ++x)
        s.region[s.volume.grid.index(x, y, z)] = in_brain(box.origin[0] + x, box.origin[1] + y, box.origin[2] + z);
  return true;
}

// A whole volume, or (with a label file) the voxels of every non-zero label.
bool load_source(const std::string& path, const std::string& labels, const std::string& name, Source& s) {
  auto v = read_volume(path);
  if (!v) return false;
  s.name = name;
  s.volume = std::move(*v);
  if (!labels.empty()) {
    auto l = read_labels(labels);
    if (!l || l->labels.size() != s.volume.data.size()) return false;
    s.region.resize(l->labels.size());
    for (size_t i = 0; i < l->labels.size(); ++i) s.region[i] = l->labels[i] != 0;
  }
  return true;
}

// Example regions: tissue only where a photo has background. Near-white glass and black padding
// of the H&E slide; the blue gel around the Visible Woman head section.
void mask_tissue(Image& image, bool blue_background) {
  image.mask.resize(static_cast<size_t>(image.width) * image.height);
  for (size_t p = 0; p < image.mask.size(); ++p) {
    const float* c = &image.rgb[p * 3];
    const float lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
    image.mask[p] = blue_background ? !(c[2] > c[0] + 0.08f && c[2] > c[1]) && hi > 0.08f : lo < 0.85f && hi > 0.05f;
  }
}

double mask_share(const Image& image) {
  if (image.mask.empty()) return 1.0;
  size_t inside = 0;
  for (uint8_t m : image.mask) inside += m != 0;
  return double(inside) / double(image.mask.size());
}

bool load_examples(const std::string& data, std::vector<Example>& examples) {
  const std::string itk = "/usr/share/doc/insighttoolkit5-examples/examples/Data/";
  struct Spec {
    std::string name, path;
    bool alpha;
    int tissue;
  };  // tissue: 0 none, 1 slide, 2 blue gel
  const Spec specs[] = {
      {"H&E slide (tissue)", data + "/colour/cptac_brca_he_wsi_1680x1547.png", false, 1},
      {"Visible Woman head (tissue)", itk + "VisibleWomanHeadSlice.png", false, 2},
      {"Visible Woman eye", itk + "VisibleWomanEyeSlice.png", false, 0},
      {"embark 1", data + "/textures/embark_unsplash_1.jpg", false, 0},
      {"embark 2", data + "/textures/embark_unsplash_2.jpg", false, 0},
      {"embark 3", data + "/textures/embark_unsplash_3.jpg", false, 0},
      {"embark bricks (alpha)", data + "/textures/embark_unsplash_bricks.png", true, 0},
  };
  std::printf(
      "\n| example | size | region | shrunk to | sigma l / alpha / beta | subsampled / full | box filter / full |\n"
      "|---|---|---:|---|---|---|---|\n");
  for (const Spec& s : specs) {
    auto image = read_image(s.path, s.alpha);
    if (!image) {
      std::fprintf(stderr, "color_transfer: %s\n", image.error().message.c_str());
      return false;
    }
    Example e;
    e.name = s.name;
    e.full = std::move(*image);
    if (s.tissue) mask_tissue(e.full, s.tissue == 2);
    e.shrunk = shrink_example(e.full, kExamplePixels);
    e.boxed = box_shrink(e.full, kExamplePixels);
    const auto full = lab_sigma(example_rgb(e.full)), sub = lab_sigma(example_rgb(e.shrunk)),
               box = lab_sigma(example_rgb(e.boxed));
    std::printf("| %s | %dx%d | %.1f%% | %dx%d | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f | %.3f / %.3f / %.3f |\n",
                s.name.c_str(), e.full.width, e.full.height, 100.0 * mask_share(e.full), e.shrunk.width,
                e.shrunk.height, full[0], full[1], full[2], sub[0] / full[0], sub[1] / full[1], sub[2] / full[2],
                box[0] / full[0], box[1] / full[1], box[2] / full[2]);
    examples.push_back(std::move(e));
  }
  return true;
}

struct Row {
  double identity = 0, reinhard = 0, clusters = 0, old_clusters = 0;
  std::array<double, 3> sigma{}, old_sigma{};  // output sigma over the example's, per channel
  double fit_rate = 0, transfer_rate = 0;
  size_t ne = 0, ns = 0;
};

Row measure(const Source& s, const Example& e) {
  Row row;
  const std::vector<float> target = example_rgb(e.full);
  const auto target_sigma = lab_sigma(target);
  auto relative_sigma = [&](const std::vector<float>& rgb) {
    auto sd = lab_sigma(rgb);
    for (int j = 0; j < 3; ++j) sd[j] /= target_sigma[j];
    return sd;
  };
  row.identity = sliced_wasserstein_lab(target, identity_rgb(s));
  TransferOptions options;
  TransferReport report;
  if (auto out = transfer_colors(s.volume, s.region, e.shrunk, options, &report)) {
    const auto rgb = region_rgb(*out, s.region);
    row.clusters = sliced_wasserstein_lab(target, rgb);
    row.sigma = relative_sigma(rgb);
    row.ne = report.example.clusters.size(), row.ns = report.source.clusters.size();
    row.fit_rate = report.region_voxels / report.fit_seconds;
    row.transfer_rate = s.volume.grid.voxel_count() / report.transfer_seconds;
  }
  TransferOptions old = options;
  old.match_marginals = false;
  if (auto out = transfer_colors(s.volume, s.region, e.boxed, old)) {
    const auto rgb = region_rgb(*out, s.region);
    row.old_clusters = sliced_wasserstein_lab(target, rgb);
    row.old_sigma = relative_sigma(rgb);
  }
  TransferOptions rein = options;
  rein.method = TransferOptions::Method::reinhard;
  if (auto out = transfer_colors(s.volume, s.region, e.shrunk, rein))
    row.reinhard = sliced_wasserstein_lab(target, region_rgb(*out, s.region));
  return row;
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
  std::vector<Source> sources(4);
  const std::string seg = data + "/segmented/";
  if (!load_brain(data, sources[0]) ||
      !load_source(seg + "totalseg_abdomen_ct_122x101x30_i16.nii.gz", "", "TotalSeg abdomen CT, whole", sources[1]) ||
      !load_source(seg + "totalseg_abdomen_mr_117x91x20_i16.nii.gz",
                   seg + "totalseg_abdomen_mr_seg_117x91x20_u8.nii.gz", "TotalSeg abdomen MR, organs", sources[2]) ||
      !load_source(data + "/volumes/ct_head_pitch_175x248x58_u8.nii.gz", "", "head CT (pitch), head", sources[3])) {
    std::fprintf(stderr, "color_transfer: cannot read the source volumes under %s\n", data.c_str());
    return 1;
  }
  // The head, not the air: 65% of this CT is the single value 0 (outside the scan), which any
  // colour that is a function of the source value must paint in one colour.
  {
    Source& ct = sources[3];
    ct.region.resize(ct.volume.data.size());
    for (size_t i = 0; i < ct.region.size(); ++i) ct.region[i] = ct.volume.data[i] > 0;
  }
  std::vector<Example> examples;
  if (!load_examples(data, examples)) return 1;

  std::printf(
      "\nSW = raw sliced Wasserstein-1 in l-alpha-beta (64 directions) between the full example region and\n"
      "the result's region; ratio = clusters / Reinhard (targets: <= 0.6 every pair, <= 0.5 half of them).\n"
      "old = box-filter shrinking and the plain Eq. 3 blend. sigma = output sigma over the example's, l / alpha / "
      "beta.\n");
  std::printf(
      "\n| source | example | Ne | Ns | SW identity | SW Reinhard | SW clusters | ratio | old SW | old ratio "
      "| sigma | old sigma | fit Mvox/s | transfer Mvox/s |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  int pairs = 0, within_06 = 0, within_05 = 0, old_06 = 0, old_05 = 0;
  double worst = 0;
  std::vector<std::string> misses;
  for (const Source& s : sources)
    for (const Example& e : examples) {
      const Row r = measure(s, e);
      const double ratio = r.clusters / r.reinhard, old_ratio = r.old_clusters / r.reinhard;
      ++pairs, within_06 += ratio <= 0.6, within_05 += ratio <= 0.5, old_06 += old_ratio <= 0.6,
          old_05 += old_ratio <= 0.5;
      worst = std::max(worst, ratio);
      std::printf(
          "| %s | %s | %zu | %zu | %.4f | %.4f | %.4f | **%.2f**%s | %.4f | %.2f | %.2f / %.2f / %.2f | %.2f / %.2f / "
          "%.2f "
          "| %.1f | %.0f |\n",
          s.name.c_str(), e.name.c_str(), r.ne, r.ns, r.identity, r.reinhard, r.clusters, ratio,
          ratio > 0.6   ? " (miss)"
          : ratio > 0.5 ? " (> 0.5)"
                        : "",
          r.old_clusters, old_ratio, r.sigma[0], r.sigma[1], r.sigma[2], r.old_sigma[0], r.old_sigma[1], r.old_sigma[2],
          r.fit_rate / 1e6, r.transfer_rate / 1e6);
      if (ratio > 0.5) misses.push_back(s.name + " / " + e.name);
      std::fflush(stdout);
    }
  std::printf("\npairs: %d; ratio <= 0.6: %d (old %d); ratio <= 0.5: %d (old %d); worst ratio %.2f\n", pairs, within_06,
              old_06, within_05, old_05, worst);
  for (const std::string& m : misses) std::printf("ratio above 0.5: %s\n", m.c_str());

  // Throughput of the paths the table above does not time: direct Eq. 2/3 per scalar voxel (no
  // table), and a colour source (no honest colour volume is in the data: an RGB result recoloured).
  {
    const Source& s = sources[0];
    TransferOptions direct;
    direct.scalar_lookup_table = false;
    TransferReport report;
    if (auto rgb = transfer_colors(s.volume, s.region, examples[0].shrunk, direct, &report)) {
      std::printf("\ndirect scalar path (%s, %lld voxels): %.1f Mvoxel/s\n", s.name.c_str(),
                  static_cast<long long>(s.volume.grid.voxel_count()),
                  s.volume.grid.voxel_count() / report.transfer_seconds / 1e6);
      const Source colour{"recoloured RGB", std::move(*rgb), s.region};
      TransferOptions plain;
      plain.match_marginals = false;
      TransferReport colour_report, plain_report;
      if (transfer_colors(colour.volume, colour.region, examples[5].shrunk, TransferOptions{}, &colour_report) &&
          transfer_colors(colour.volume, colour.region, examples[5].shrunk, plain, &plain_report))
        std::printf(
            "colour-source path (an RGB result recoloured, timing only): %.1f Mvoxel/s; plain Eq. 3 (no marginals): "
            "%.1f\n",
            colour.volume.grid.voxel_count() / colour_report.transfer_seconds / 1e6,
            colour.volume.grid.voxel_count() / plain_report.transfer_seconds / 1e6);
    }
  }
  return 0;
}

// Stage 4 of the bake, after the cubes: the tiling all objects share and the object table
// (OBJS records, OTFN opacity tables), from the recipe and what the object stages made.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "limner/tiling.h"
#include "pipeline_internal.h"

namespace limner::detail {

Result<SharedTiling> make_shared_tiling(const Recipe& recipe, const Inputs& in, std::span<const ObjectWork> work) {
  SharedTiling t;
  t.colours = recipe.settings.colours;
  t.cell_voxels = effective_render_scale(recipe.objects[0], in.volume.grid, work[0].default_render_scale);
  t.slot = 1;
  for (size_t i = 0; i < work.size(); ++i) {
    t.cell_voxels = std::min(t.cell_voxels,
                             effective_render_scale(recipe.objects[i], in.volume.grid, work[i].default_render_scale));
    t.slot = std::max(t.slot, work[i].cubes.cube_size + 2 * kAtlasGutter);
  }
  // The finest object's cells cover the volume, turned (SPEC.md "Texture lookup"): cell axis i
  // spans sum_j |R_ij| A_j X_j lookup units of it, and one cell more keeps the clamp at the border
  // unused. Coarser objects scale their lookups about the same centre.
  t.oblique = kBakeObliqueTiling;
  float axis_scale[3];
  pack::lookup_axis_scale(pack::kTilingMetricSpace, in.volume.grid.spacing.data(), axis_scale);
  for (size_t a = 0; a < 3; ++a) {
    double span = 0;
    for (size_t j = 0; j < 3; ++j) {
      const double turn = t.oblique ? std::abs(pack::oblique_tiling(int(a), int(j))) : double(a == j);
      span += turn * double(axis_scale[j]) * double(in.volume.grid.dims[j]);
    }
    t.dims[a] = uint32_t(std::ceil(span / double(t.cell_voxels))) + (t.oblique ? 1 : 0);
  }
  t.seed = derive_seed(recipe.settings.seed, 0x7111);
  auto tiling = make_tiling(t.dims, uint32_t(t.colours), t.seed);
  if (!tiling.ok()) return tiling.error();
  t.cells.assign(tiling->cells.begin(), tiling->cells.end());
  return t;
}

// Default opacity ramp over `entries` values spanning the pack volume's range: a smooth step from
// the region's 2nd to its 30th percentile (label objects) or a smooth band over [lo, hi]
// (value-range objects), times the object's opacity. The percentiles come from a histogram of
// fixed resolution, so the OBJS value range does not depend on the table size.
std::vector<float> opacity_ramp(const ObjectSpec& o, std::span<const float> region_values, float vmin, float vmax,
                                int entries, float& p_lo, float& p_hi) {
  constexpr int kBins = 256;
  std::vector<float> tf(size_t(entries), 0.0f);
  const float span = vmax > vmin ? vmax - vmin : 1.0f;
  auto smooth = [](float a, float b, float x) {
    const float t = std::clamp((x - a) / std::max(b - a, 1e-6f), 0.0f, 1.0f);
    return t * t * (3 - 2 * t);
  };
  auto entry_value = [&](int i) { return vmin + span * float(i) / float(entries - 1); };
  if (o.by_value_range) {
    p_lo = o.value_lo, p_hi = o.value_hi;
    const float w = 0.1f * (o.value_hi - o.value_lo);
    for (int i = 0; i < entries; ++i) {
      const float v = entry_value(i);
      tf[size_t(i)] =
          o.opacity * smooth(o.value_lo - w, o.value_lo + w, v) * (1 - smooth(o.value_hi - w, o.value_hi + w, v));
    }
    return tf;
  }
  std::vector<int64_t> hist(kBins, 0);
  for (float v : region_values) hist[size_t(std::clamp(int((v - vmin) / span * (kBins - 1) + 0.5f), 0, kBins - 1))]++;
  auto percentile = [&](double q) {
    const double want = q * double(region_values.size());
    double acc = 0;
    for (int i = 0; i < kBins; ++i)
      if ((acc += double(hist[size_t(i)])) >= want) return vmin + span * float(i) / float(kBins - 1);
    return vmax;
  };
  p_lo = percentile(0.02), p_hi = percentile(0.98);
  const float a = p_lo, b = std::max(percentile(0.30), p_lo + span / float(kBins - 1));
  for (int i = 0; i < entries; ++i) tf[size_t(i)] = o.opacity * smooth(a, b, entry_value(i));
  return tf;
}

ObjectTables make_object_tables(const Recipe& recipe, const Inputs& in, std::span<ObjectWork> work) {
  const size_t n = work.size();
  ObjectTables t;
  t.entries = recipe.settings.opacity_entries;
  t.records.resize(n);
  t.opacity.resize(size_t(t.entries) * n);
  // Region values for the opacity ramps, gathered in one pass.
  std::vector<std::vector<float>> region_values(n);
  for (size_t i = 0; i < n && i < in.object_moments.size(); ++i)  // their sizes, known since load
    region_values[i].reserve(size_t(in.object_moments[i].count));
  for (size_t v = 0; v < in.object_of_voxel.size(); ++v)
    if (const uint16_t o = in.object_of_voxel[v]) region_values[o - 1].push_back(in.volume.data[v]);
  for (size_t i = 0; i < n; ++i) {
    const ObjectSpec& o = recipe.objects[i];
    pack::ObjectParams& p = t.records[i];
    std::memset(&p, 0, sizeof(p));
    p.label = uint32_t(i + 1);
    p.flags = (o.visible ? uint32_t(pack::kObjectVisible) : 0u) | uint32_t(pack::kObjectHasCubes) |
              (o.by_value_range ? uint32_t(pack::kObjectByValueRange) : 0u);
    std::snprintf(p.name, sizeof(p.name), "%s", o.name.c_str());
    float lo = 0, hi = 0;
    const auto tf = opacity_ramp(o, region_values[i], in.vmin, in.vmax, t.entries, lo, hi);
    std::copy(tf.begin(), tf.end(), t.opacity.begin() + ptrdiff_t(size_t(t.entries) * i));
    p.value_min = lo, p.value_max = hi;
    p.render_scale = effective_render_scale(o, in.volume.grid, work[i].default_render_scale);
    work[i].report.render_scale = p.render_scale;
    p.ambient = o.ambient, p.diffuse = o.diffuse, p.opacity = o.opacity;
    for (int c = 0; c < 3; ++c) p.silhouette_rgb[c] = o.silhouette_rgb[size_t(c)];
    p.silhouette_strength = o.silhouette_strength;
    p.atlas_set = uint32_t(i);
    p.cube_size = uint32_t(work[i].cubes.cube_size);
    p.opacity_tf = uint32_t(i);
    p.texture_source = o.cubes_from_pack.empty() ? 0 : 1;
    p.input_hash = work[i].report.input_hash;
    work[i].report.region_voxels = int64_t(region_values[i].size());
  }
  return t;
}

}  // namespace limner::detail

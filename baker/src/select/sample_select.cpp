// Automatic sample selection (paper section 5: "the largest sample volume from the whole dataset"
// with the texture statistics closest to the example). Candidate boxes on a coarse grid of
// origins and a few sizes are scored in O(1) each from summed-area tables of per-cell feature
// sums and of the object's region, so the whole volume is searched in milliseconds.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "limner/sample_select.h"

namespace limner {
namespace {

constexpr size_t kF = FeatureSums::kFields;
using Cells = std::array<int64_t, 3>;

void to_fields(const FeatureSums& s, double* f) {
  f[0] = s.count, f[1] = s.value, f[2] = s.value2, f[3] = s.gradient, f[4] = s.contrast;
  std::copy(s.histogram.begin(), s.histogram.end(), f + 5);
  std::copy(s.gradient_histogram.begin(), s.gradient_histogram.end(), f + 5 + s.histogram.size());
}

FeatureSums from_fields(const double* f) {
  FeatureSums s;
  s.count = f[0], s.value = f[1], s.value2 = f[2], s.gradient = f[3], s.contrast = f[4];
  std::copy(f + 5, f + 5 + s.histogram.size(), s.histogram.begin());
  std::copy(f + 5 + s.histogram.size(), f + kF, s.gradient_histogram.begin());
  return s;
}

// Summed-area tables: (cells + 1)^3 x fields, cell (i,j,k) stored at (i+1, j+1, k+1) and then
// turned into inclusive prefix sums by one cumulative pass per axis.
size_t table_at(const Cells& c, size_t fields, int64_t i, int64_t j, int64_t k) {
  return size_t((k * (c[1] + 1) + j) * (c[0] + 1) + i) * fields;
}

std::vector<double> make_table(const Cells& c, size_t fields) {
  return std::vector<double>(size_t((c[0] + 1) * (c[1] + 1) * (c[2] + 1)) * fields, 0.0);
}

void integrate(std::vector<double>& t, const Cells& c, size_t fields) {
  const size_t stride[3] = {fields, fields * size_t(c[0] + 1), fields * size_t((c[0] + 1) * (c[1] + 1))};
  for (int a = 0; a < 3; ++a)
    for (int64_t k = 0; k <= c[2]; ++k)
      for (int64_t j = 0; j <= c[1]; ++j)
        for (int64_t i = 0; i <= c[0]; ++i) {
          const int64_t p[3] = {i, j, k};
          if (p[a] == 0) continue;
          double* dst = &t[table_at(c, fields, i, j, k)];
          const double* src = dst - stride[a];
          for (size_t f = 0; f < fields; ++f) dst[f] += src[f];
        }
}

// Sum over cells [c0, c1) into out[fields]: the 8 corners, signed by how many sit at c0.
void table_sum(const std::vector<double>& t, const Cells& c, size_t fields, const Cells& c0, const Cells& c1,
               double* out) {
  std::fill(out, out + fields, 0.0);
  for (unsigned corner = 0; corner < 8; ++corner) {
    const double sign = (3 - std::popcount(corner)) % 2 == 0 ? 1.0 : -1.0;
    const double* src = &t[table_at(c, fields, (corner & 1) ? c1[0] : c0[0], (corner & 2) ? c1[1] : c0[1],
                                    (corner & 4) ? c1[2] : c0[2])];
    for (size_t f = 0; f < fields; ++f) out[f] += sign * src[f];
  }
}

int64_t cell_span(int64_t c0, int64_t c1, int64_t step, int64_t dim) { return std::min(c1 * step, dim) - c0 * step; }

// Per cell: region voxels, and the cell's voxels again if the region comes within `reach` cells.
std::vector<double> region_table(const VolumeCells& vc, std::span<const uint8_t> region, int64_t reach) {
  const auto [X, Y, Z] = vc.field.dims;
  const Cells& c = vc.cells;
  std::vector<double> count(size_t(c[0] * c[1] * c[2]), 0.0);
  for (int64_t z = 0; z < Z; ++z)
    for (int64_t y = 0; y < Y; ++y) {
      const uint8_t* row = region.data() + (z * Y + y) * X;
      double* crow = count.data() + ((z / vc.step) * c[1] + y / vc.step) * c[0];
      for (int64_t i = 0; i < c[0]; ++i) {
        int64_t n = 0;
        for (int64_t x = i * vc.step; x < std::min(X, (i + 1) * vc.step); ++x) n += row[x] != 0;
        crow[i] += double(n);
      }
    }
  std::vector<double> occupied = make_table(c, 1);
  for (int64_t k = 0; k < c[2]; ++k)
    for (int64_t j = 0; j < c[1]; ++j)
      for (int64_t i = 0; i < c[0]; ++i)
        occupied[table_at(c, 1, i + 1, j + 1, k + 1)] = count[size_t((k * c[1] + j) * c[0] + i)] > 0;
  integrate(occupied, c, 1);
  std::vector<double> t = make_table(c, 2);
  for (int64_t k = 0; k < c[2]; ++k)
    for (int64_t j = 0; j < c[1]; ++j)
      for (int64_t i = 0; i < c[0]; ++i) {
        const Cells lo{std::max<int64_t>(0, i - reach), std::max<int64_t>(0, j - reach),
                       std::max<int64_t>(0, k - reach)};
        const Cells hi{std::min(c[0], i + reach + 1), std::min(c[1], j + reach + 1), std::min(c[2], k + reach + 1)};
        double near = 0;
        table_sum(occupied, c, 1, lo, hi, &near);
        const double voxels =
            double(cell_span(i, i + 1, vc.step, X) * cell_span(j, j + 1, vc.step, Y) * cell_span(k, k + 1, vc.step, Z));
        double* dst = &t[table_at(c, 2, i + 1, j + 1, k + 1)];
        dst[0] = count[size_t((k * c[1] + j) * c[0] + i)];
        dst[1] = near > 0.5 ? voxels : 0.0;
      }
  integrate(t, c, 2);
  return t;
}

// Box shapes in cells: every combination of sides 4C, 3C and 2C, each clipped to the volume.
std::vector<Cells> box_shapes(const VolumeCells& vc, int64_t C) {
  std::vector<Cells> shapes;
  auto cells_of = [&](int64_t side, size_t axis) { return std::min((side + vc.step - 1) / vc.step, vc.cells[axis]); };
  for (int64_t sx : {4 * C, 3 * C, 2 * C})
    for (int64_t sy : {4 * C, 3 * C, 2 * C})
      for (int64_t sz : {4 * C, 3 * C, 2 * C}) {
        const Cells s{cells_of(sx, 0), cells_of(sy, 1), cells_of(sz, 2)};
        if (std::find(shapes.begin(), shapes.end(), s) == shapes.end()) shapes.push_back(s);
      }
  return shapes;
}

// Origins 0, stride, 2 stride, ... and the last one, so boxes reach every face.
std::vector<int64_t> origins(int64_t cells, int64_t size, int64_t stride) {
  std::vector<int64_t> o;
  for (int64_t i = 0; i + size <= cells; i += stride) o.push_back(i);
  if (o.empty() || o.back() != cells - size) o.push_back(cells - size);
  return o;
}

// The worst score that still competes with `best` on size.
double tolerated(double best, const SampleSearch& o, int pass) {
  return best + (pass == 1 ? o.size_tolerance_inside : o.size_tolerance) * std::max(1.0, best);
}

// Box [c0, c1) of cells in voxels, with its inside and near fractions.
SampleChoice candidate(const VolumeCells& vc, const std::vector<double>& reg, const Cells& c0, const Cells& c1) {
  SampleChoice s;
  for (size_t a = 0; a < 3; ++a) {
    s.box.origin[a] = c0[a] * vc.step;
    s.box.size[a] = cell_span(c0[a], c1[a], vc.step, vc.field.dims[a]);
  }
  double r[2];
  table_sum(reg, vc.cells, 2, c0, c1, r);
  const double voxels = double(s.box.voxel_count());
  s.inside = r[0] / voxels, s.near = r[1] / voxels;
  return s;
}

// The pass's winner (size 0 if no box qualifies): the largest box within the tolerance of the
// pass's best score. Pass 1 takes only boxes mostly inside the region.
SampleChoice best_of_pass(const VolumeCells& vc, const std::vector<double>& reg, const TextureFeatures& target,
                          const SampleSearch& o, int pass, int64_t& scored) {
  const int64_t C = o.cube_size, stride = std::max<int64_t>(1, (C + vc.step) / (2 * vc.step));
  std::vector<SampleChoice> kept;  // those that can still come within the size tolerance
  double best = 1e300;
  for (const Cells& shape : box_shapes(vc, C)) {
    const auto ox = origins(vc.cells[0], shape[0], stride), oy = origins(vc.cells[1], shape[1], stride),
               oz = origins(vc.cells[2], shape[2], stride);
    for (int64_t k : oz)
      for (int64_t j : oy)
        for (int64_t i : ox) {
          const Cells c0{i, j, k}, c1{i + shape[0], j + shape[1], k + shape[2]};
          SampleChoice s = candidate(vc, reg, c0, c1);
          if (s.box.size[0] < 2 * C || s.box.size[1] < 2 * C || s.box.size[2] < 2 * C) continue;
          if (pass == 1 && s.inside < o.first_pass_inside) continue;
          const double leave = o.inside_weight * (1 - s.inside) + o.near_weight * (1 - s.near);
          if (leave > tolerated(best, o, pass)) continue;  // a lower bound of the score
          s.distance = feature_distance(vc.box_sums(c0, c1).features(), target);
          s.score = s.distance + leave;
          s.pass = pass;
          ++scored;
          if (s.score > tolerated(best, o, pass)) continue;
          best = std::min(best, s.score);
          kept.push_back(s);
        }
  }
  SampleChoice choice;
  for (const SampleChoice& s : kept) {
    if (s.score > tolerated(best, o, pass)) continue;
    const int64_t v = s.box.voxel_count(), cv = choice.box.voxel_count();
    if (v > cv || (v == cv && s.score < choice.score)) choice = s;
  }
  return choice;
}

}  // namespace

VolumeCells build_volume_cells(FeatureField field, int64_t step) {
  VolumeCells vc;
  const auto [X, Y, Z] = field.dims;
  if (step <= 0) step = std::max<int64_t>(2, int64_t(std::ceil(std::cbrt(double(X * Y * Z) / 150000.0))));
  vc.step = step;
  for (size_t a = 0; a < 3; ++a) vc.cells[a] = (field.dims[a] + step - 1) / step;
  const Cells& c = vc.cells;
  vc.table = make_table(c, kF);
  // Slabs of one cell row in z write disjoint table entries: built in parallel.
  tbb::parallel_for(int64_t(0), c[2], [&](int64_t k) {
    std::vector<FeatureSums> row(static_cast<size_t>(c[0]));
    for (int64_t j = 0; j < c[1]; ++j) {
      std::fill(row.begin(), row.end(), FeatureSums{});
      for (int64_t z = k * step; z < std::min(Z, (k + 1) * step); ++z)
        for (int64_t y = j * step; y < std::min(Y, (j + 1) * step); ++y)
          for (int64_t i = 0; i < c[0]; ++i)
            field.accumulate_row(i * step, std::min(X, (i + 1) * step), y, z, row[size_t(i)]);
      for (int64_t i = 0; i < c[0]; ++i) to_fields(row[size_t(i)], &vc.table[table_at(c, kF, i + 1, j + 1, k + 1)]);
    }
  });
  integrate(vc.table, c, kF);
  vc.field = std::move(field);
  return vc;
}

FeatureSums VolumeCells::box_sums(std::array<int64_t, 3> c0, std::array<int64_t, 3> c1) const {
  double f[kF];
  table_sum(table, cells, kF, c0, c1, f);
  return from_fields(f);
}

SampleChoice search_sample(const VolumeCells& vc, std::span<const uint8_t> region, const TextureFeatures& target,
                           const SampleSearch& options) {
  for (size_t a = 0; a < 3; ++a)
    if (vc.field.dims[a] < 2 * options.cube_size) return SampleChoice{};
  const std::vector<double> reg = region_table(vc, region, (options.cube_size + vc.step - 1) / vc.step);
  // Pass 1: the boxes mostly inside the region. Pass 2, only if there are none: all boxes.
  int64_t scored = 0;
  SampleChoice choice = best_of_pass(vc, reg, target, options, 1, scored);
  if (choice.box.voxel_count() == 0) choice = best_of_pass(vc, reg, target, options, 2, scored);
  choice.candidates = scored;
  return choice;
}

}  // namespace limner

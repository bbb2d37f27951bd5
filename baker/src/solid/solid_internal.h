// Internals of solid synthesis: flat arrays with explicit dims, one adapter file per library
// (pca.cpp: Eigen, nn_index.cpp: nanoflann).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "limner/solid.h"

namespace limner::solid {

// An image level of the example pyramid: `channels` floats per pixel, x fastest.
struct Plane {
  int width = 0, height = 0, channels = 0;
  std::vector<float> values;
  const float* at(int x, int y) const {
    return values.data() + (size_t(y) * size_t(width) + size_t(x)) * size_t(channels);
  }
};

// A periodic volume level: `channels` floats per voxel, x fastest.
struct Grid {
  std::array<int64_t, 3> dims{0, 0, 0};
  int channels = 0;
  std::vector<float> values;
  int64_t voxels() const { return dims[0] * dims[1] * dims[2]; }
  // Index of (x, y, z) with every coordinate wrapped into the grid.
  int64_t wrap_index(int64_t x, int64_t y, int64_t z) const {
    auto w = [](int64_t v, int64_t n) { return ((v % n) + n) % n; };
    return w(x, dims[0]) + dims[0] * (w(y, dims[1]) + dims[1] * w(z, dims[2]));
  }
};

// Principal components of row vectors: mean and the first `dims` unit axes (largest variance
// first), so that project() keeps most of the neighbourhood's variance in few numbers.
struct Projection {
  int input_dims = 0, output_dims = 0;
  std::vector<float> mean;   // input_dims
  std::vector<float> axes;   // input_dims x output_dims: component o of input i at i * output_dims + o
  double kept_variance = 0;  // share of the total variance the axes keep
  void project(const float* in, float* out) const;
};
// rows: count x input_dims; fitted on at most `max_rows` evenly strided rows.
Projection fit_projection(std::span<const float> rows, int input_dims, int output_dims, size_t max_rows = 20000);

// Exact or (1 + eps)-approximate nearest neighbour among fixed points (a k-d tree).
class NearestIndex {
 public:
  NearestIndex(std::vector<float> points, int dims);  // points: count x dims
  ~NearestIndex();
  NearestIndex(const NearestIndex&) = delete;
  NearestIndex& operator=(const NearestIndex&) = delete;
  // The index of the nearest point and its squared distance. Thread-safe.
  uint32_t nearest(const float* query, float eps, float& distance2) const;
  // The indices of the `k` nearest points (fewer if there are fewer), nearest first. Thread-safe.
  size_t nearest_k(const float* query, size_t k, uint32_t* indices, float* distances2) const;
  size_t size() const;

 private:
  struct Tree;
  std::unique_ptr<Tree> tree_;
};

}  // namespace limner::solid

namespace limner::solid {

inline constexpr int kColour = 3;  // channels matched and written
inline constexpr int kHistogramBins = 16;
inline constexpr int kTreeDims =
    8;  // leading PCA dimensions the k-d tree indexes (k-d trees lose their edge beyond ~10)
inline constexpr int kCoherentSet = 8;  // similar neighbourhoods kept per example neighbourhood (k-coherence)

using ColourHistogram = std::array<float, kColour * kHistogramBins>;
// Per channel, bins over [0, 1]; 1 = as many as a uniform distribution puts there.
ColourHistogram colour_histogram(const float* values, size_t count, int stride);

// One pyramid level of the example: its valid neighbourhood centres with their reduced vectors,
// a k-d tree over their leading dimensions, and each centre's most similar other centres.
struct ExampleLevel {
  Plane colour;  // kColour channels
  Plane guide;   // 1 channel, or empty
  int neighbourhood = 7;
  std::vector<uint32_t> centres;         // pixel index (y * width + x) of every searched neighbourhood
  std::vector<int32_t> centre_of_pixel;  // per pixel: index into centres, -1 = none
  Projection projection;
  int dims = 0;                        // of each vector: PCA dimensions (+ 1 for the guide)
  std::vector<float> vectors;          // centres x dims
  float guide_scale = 0;               // multiplies the guide value in the last dimension
  std::unique_ptr<NearestIndex> tree;  // over the first kTreeDims PCA dimensions (+ guide)
  std::vector<uint32_t> coherent;      // centres x kCoherentSet centre indices, nearest first
  ColourHistogram histogram{};
  int tree_dims() const;
  // The tree's part of a full vector.
  void tree_vector(const float* full, float* out) const;
  // A query's full vector from its raw colour neighbourhood and guide value.
  void make_vector(const float* raw, float guide_value, float* out) const;
};

// Raw colour neighbourhood: n x n x kColour, row-major as (row j, column i).
template <class Fetch>
void gather_neighbourhood(int n, Fetch fetch, float* out) {
  const int h = n / 2;
  for (int j = -h; j <= h; ++j)
    for (int i = -h; i <= h; ++i) {
      const float* v = fetch(i, j);
      for (int c = 0; c < kColour; ++c) *out++ = v[c];
    }
}

// Errors when the level has too few neighbourhoods (a small or mostly masked example).
struct LevelInput {
  Plane colour, guide;
  std::vector<uint8_t> mask;  // per pixel, empty = all
};
std::unique_ptr<ExampleLevel> make_example_level(LevelInput in, int neighbourhood, int pca_dims, float guide_weight,
                                                 std::string& error);
Plane half_plane(const Plane& p);
std::vector<uint8_t> half_mask(const std::vector<uint8_t>& mask, int width, int height);  // of the finer level

}  // namespace limner::solid

namespace limner::solid {
Grid half_grid(const Grid& g);    // 2x2x2 box mean
Grid double_grid(const Grid& g);  // trilinear, periodic
}  // namespace limner::solid

namespace limner {
// Each pyramid level of a prepared example, and the options it was prepared with.
struct PreparedExample::Levels {
  std::vector<std::unique_ptr<solid::ExampleLevel>> finest_first;
  int levels = 0, neighbourhood = 0, pca_dims = 0;
  float guide_weight = 0;
  bool guided = false;
  int width = 0, height = 0;  // of the example
};
}  // namespace limner

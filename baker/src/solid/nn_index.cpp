// The k-d tree of example neighbourhoods: nanoflann (the only file that includes it).
#include <nanoflann.hpp>

#include "solid_internal.h"

namespace limner::solid {

namespace {
// nanoflann's dataset interface over a flat count x dims array.
struct FlatPoints {
  std::vector<float> values;
  int dims = 0;
  size_t kdtree_get_point_count() const { return values.size() / size_t(dims); }
  float kdtree_get_pt(size_t index, size_t d) const { return values[index * size_t(dims) + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const {
    return false;
  }
};
using Tree =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FlatPoints>, FlatPoints, -1, uint32_t>;
}  // namespace

struct NearestIndex::Tree {
  FlatPoints points;
  solid::Tree tree;
  Tree(std::vector<float> values, int dims)
      : points{std::move(values), dims}, tree(dims, points, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {
    tree.buildIndex();
  }
};

NearestIndex::NearestIndex(std::vector<float> points, int dims)
    : tree_(std::make_unique<Tree>(std::move(points), dims)) {}
NearestIndex::~NearestIndex() = default;

size_t NearestIndex::size() const { return tree_->points.kdtree_get_point_count(); }

uint32_t NearestIndex::nearest(const float* query, float eps, float& distance2) const {
  uint32_t index = 0;
  distance2 = 0;
  nanoflann::KNNResultSet<float, uint32_t> result(1);
  result.init(&index, &distance2);
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams(0, eps));
  return index;
}

size_t NearestIndex::nearest_k(const float* query, size_t k, uint32_t* indices, float* distances2) const {
  nanoflann::KNNResultSet<float, uint32_t> result(k);
  result.init(indices, distances2);
  tree_->tree.findNeighbors(result, query, nanoflann::SearchParams());
  return result.size();
}

}  // namespace limner::solid

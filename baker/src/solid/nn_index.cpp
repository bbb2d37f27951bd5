// The k-d tree of example neighbourhoods: nanoflann (the only file that includes it).
#include <nanoflann.hpp>

#include <memory>
#include <variant>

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
// The tree for a dimension count fixed at compile time (-1: any), so that distances unroll.
template <int Dims>
using TreeOf =
    nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<float, FlatPoints>, FlatPoints, Dims, uint32_t>;

template <class T>
void find(const T& tree, const float* query, nanoflann::KNNResultSet<float, uint32_t>& result, float eps) {
  tree.findNeighbors(result, query, nanoflann::SearchParams(0, eps));
}
}  // namespace

// The tree dimensions the synthesis uses (kTreeDims, plus one with a guide) have their own
// instantiations; the results are the same as the general tree's.
struct NearestIndex::Tree {
  FlatPoints points;
  std::variant<std::unique_ptr<TreeOf<kTreeDims>>, std::unique_ptr<TreeOf<kTreeDims + 1>>, std::unique_ptr<TreeOf<-1>>>
      tree;
  Tree(std::vector<float> values, int dims) : points{std::move(values), dims} {
    const nanoflann::KDTreeSingleIndexAdaptorParams params(16);
    if (dims == kTreeDims)
      tree = std::make_unique<TreeOf<kTreeDims>>(dims, points, params);
    else if (dims == kTreeDims + 1)
      tree = std::make_unique<TreeOf<kTreeDims + 1>>(dims, points, params);
    else
      tree = std::make_unique<TreeOf<-1>>(dims, points, params);
    std::visit([](auto& t) { t->buildIndex(); }, tree);
  }
  void search(const float* query, nanoflann::KNNResultSet<float, uint32_t>& result, float eps) const {
    std::visit([&](const auto& t) { find(*t, query, result, eps); }, tree);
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
  tree_->search(query, result, eps);
  return index;
}

size_t NearestIndex::nearest_k(const float* query, size_t k, uint32_t* indices, float* distances2) const {
  nanoflann::KNNResultSet<float, uint32_t> result(k);
  result.init(indices, distances2);
  tree_->search(query, result, 0.0f);
  return result.size();
}

}  // namespace limner::solid

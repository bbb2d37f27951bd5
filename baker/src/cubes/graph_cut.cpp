// Min-cut quilting of two equally sized blocks: Boykov-Kolmogorov max flow on a 6-connected grid
// over the free voxels only; constrained neighbours become terminal links.
// GCC 12 reports false maybe-uninitialized warnings inside Boost.Graph's edge iterators.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>
#include <boost/graph/compressed_sparse_row_graph.hpp>

#include <cmath>
#include <vector>

#include "limner/cubes.h"

namespace limner {
namespace {

// Flat graph: compressed sparse rows built in one pass (edges sorted by source), capacities and
// reverse edges in plain vectors indexed by edge index.
using Csr = boost::compressed_sparse_row_graph<boost::directedS>;
using CsrEdge = boost::graph_traits<Csr>::edge_descriptor;

// |X(t) - X(s)| summed over channels, clamped central difference along `axis`.
float gradient(std::span<const float> x, const std::array<int, 3>& dims, int channels, size_t v, int axis,
               const int c[3]) {
  const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(dims[0]) : size_t(dims[0]) * dims[1];
  const size_t lo = c[axis] > 0 ? v - stride : v, hi = c[axis] + 1 < dims[axis] ? v + stride : v;
  float g = 0;
  for (int k = 0; k < channels; ++k) g += std::fabs(x[hi * channels + k] - x[lo * channels + k]);
  return g;
}

// Calls fn(s, t, axis, coords_of_s) for every pair of face neighbours s < t, x fastest.
template <class Fn>
void for_each_neighbour_pair(const std::array<int, 3>& dims, const size_t strides[3], Fn&& fn) {
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const int cs[3] = {x, y, z};
        const size_t s = x + strides[1] * y + strides[2] * z;
        for (int axis = 0; axis < 3; ++axis)
          if (cs[axis] + 1 < dims[axis]) fn(s, s + strides[axis], axis, cs);
      }
}

}  // namespace

CutResult graph_cut(std::span<const float> a, std::span<const float> b, std::array<int, 3> dims, int channels,
                    std::span<const uint8_t> constraint, bool gradient_normalised, float b_cost) {
  const size_t n = size_t(dims[0]) * dims[1] * dims[2];
  CutResult result;
  result.take_b.assign(n, 0);
  if (n == 0 || a.size() < n * channels || b.size() < n * channels || constraint.size() < n) return result;

  auto diff = [&](size_t v) {
    float d = 0;
    for (int k = 0; k < channels; ++k) d += std::fabs(a[v * channels + k] - b[v * channels + k]);
    return d;
  };
  // Kwatra cost of the pair (s, t) along `axis`.
  auto pair_cost = [&](size_t s, size_t t, int axis, const int cs[3], const int ct[3]) {
    double m = double(diff(s)) + diff(t);
    if (gradient_normalised) {
      const double g = gradient(a, dims, channels, s, axis, cs) + gradient(a, dims, channels, t, axis, ct) +
                       gradient(b, dims, channels, s, axis, cs) + gradient(b, dims, channels, t, axis, ct);
      m /= g + 1e-3;
    }
    return m;
  };

  std::vector<long> node(n, -1);
  long free_count = 0;
  for (size_t v = 0; v < n; ++v)
    if (constraint[v] == kCutFree) node[v] = free_count++;

  const uint32_t F = uint32_t(free_count), source = F, sink = F + 1;  // source side = A, sink side = B
  // Per free voxel: n-link weight per direction (-1 = no edge) and terminal weights.
  std::vector<double> nlink(size_t(F) * 6, -1.0);
  std::vector<double> to_source(F, 0.0), to_sink(F, 0.0);
  const size_t strides[3] = {1, size_t(dims[0]), size_t(dims[0]) * dims[1]};
  for_each_neighbour_pair(dims, strides, [&](size_t s, size_t t, int axis, const int cs[3]) {
    const uint8_t ks = constraint[s], kt = constraint[t];
    if (ks == kCutIgnore || kt == kCutIgnore) return;
    if (ks != kCutFree && kt != kCutFree) return;  // fixed pairs: counted in the cost below
    int ct[3] = {cs[0], cs[1], cs[2]};
    ++ct[axis];
    const double w = pair_cost(s, t, axis, cs, ct);
    if (ks == kCutFree && kt == kCutFree) {
      nlink[size_t(node[s]) * 6 + size_t(2 * axis)] = w;      // s -> t: +axis
      nlink[size_t(node[t]) * 6 + size_t(2 * axis + 1)] = w;  // t -> s: -axis
    } else {
      const size_t f = ks == kCutFree ? s : t;
      const uint8_t other = ks == kCutFree ? kt : ks;
      (other == kCutKeepA ? to_source : to_sink)[size_t(node[f])] += w;
    }
  });

  // Taking B cuts the voxel's source link: the unary cost of B is source capacity.
  if (b_cost > 0)
    for (double& w : to_source) w += double(b_cost);

  // Edges in source order; slot[v * 8 + k] = edge index of v's k-th edge (0..5 n-links,
  // 6 to the source, 7 to the sink), so reverse edges are found without searching.
  std::vector<std::pair<uint32_t, uint32_t>> edges;
  std::vector<double> cap;
  edges.reserve(size_t(F) * 7);
  cap.reserve(size_t(F) * 7);
  std::vector<uint32_t> slot(size_t(F) * 8, UINT32_MAX);
  std::vector<long> voxel_of(F);
  for (size_t v = 0; v < n; ++v)
    if (node[v] >= 0) voxel_of[size_t(node[v])] = long(v);
  for (uint32_t v = 0; v < F; ++v) {
    const size_t vox = size_t(voxel_of[v]);
    for (int d = 0; d < 6; ++d) {
      const double w = nlink[size_t(v) * 6 + size_t(d)];
      if (w < 0) continue;
      const size_t st = strides[d / 2];
      const size_t nb = d % 2 == 0 ? vox + st : vox - st;
      slot[size_t(v) * 8 + size_t(d)] = uint32_t(edges.size());
      edges.emplace_back(v, uint32_t(node[nb]));
      cap.push_back(w);
    }
    if (to_source[v] > 0) {
      slot[size_t(v) * 8 + 6] = uint32_t(edges.size());
      edges.emplace_back(v, source);
      cap.push_back(0.0);
    }
    if (to_sink[v] > 0) {
      slot[size_t(v) * 8 + 7] = uint32_t(edges.size());
      edges.emplace_back(v, sink);
      cap.push_back(to_sink[v]);
    }
  }
  const size_t source_begin = edges.size();
  for (uint32_t v = 0; v < F; ++v)
    if (to_source[v] > 0) {
      edges.emplace_back(source, v);
      cap.push_back(to_source[v]);
    }
  const size_t sink_begin = edges.size();
  for (uint32_t v = 0; v < F; ++v)
    if (to_sink[v] > 0) {
      edges.emplace_back(sink, v);
      cap.push_back(0.0);
    }
  const size_t E = edges.size();
  std::vector<uint32_t> reverse_index(E);
  for (uint32_t v = 0; v < F; ++v) {
    const size_t vox = size_t(voxel_of[v]);
    for (int d = 0; d < 6; ++d) {
      const uint32_t e = slot[size_t(v) * 8 + size_t(d)];
      if (e == UINT32_MAX) continue;
      const size_t st = strides[d / 2];
      const size_t nb = d % 2 == 0 ? vox + st : vox - st;
      reverse_index[e] = slot[size_t(node[nb]) * 8 + size_t(d ^ 1)];
    }
  }
  {
    size_t i = source_begin, j = sink_begin;
    for (uint32_t v = 0; v < F; ++v) {
      if (to_source[v] > 0) {
        const uint32_t e = slot[size_t(v) * 8 + 6];
        reverse_index[i] = e;
        reverse_index[e] = uint32_t(i++);
      }
      if (to_sink[v] > 0) {
        const uint32_t e = slot[size_t(v) * 8 + 7];
        reverse_index[j] = e;
        reverse_index[e] = uint32_t(j++);
      }
    }
  }

  Csr g(boost::edges_are_sorted, edges.begin(), edges.end(), size_t(F) + 2);
  auto edge_index = boost::get(boost::edge_index, g);
  auto vertex_index = boost::get(boost::vertex_index, g);
  std::vector<CsrEdge> descriptor(E), reverse(E), predecessor(size_t(F) + 2);
  for (auto [it, end] = boost::edges(g); it != end; ++it) {
    const CsrEdge e = *it;
    descriptor[e.idx] = e;  // CSR edge descriptors carry their edge index
  }
  for (size_t e = 0; e < E; ++e) reverse[e] = descriptor[reverse_index[e]];
  std::vector<double> residual(E, 0.0);
  std::vector<boost::default_color_type> colour(size_t(F) + 2, boost::white_color);
  std::vector<long> distance(size_t(F) + 2, 0);
  if (F > 0)
    boost::boykov_kolmogorov_max_flow(g, boost::make_iterator_property_map(cap.begin(), edge_index),
                                      boost::make_iterator_property_map(residual.begin(), edge_index),
                                      boost::make_iterator_property_map(reverse.begin(), edge_index),
                                      boost::make_iterator_property_map(predecessor.begin(), vertex_index),
                                      boost::make_iterator_property_map(colour.begin(), vertex_index),
                                      boost::make_iterator_property_map(distance.begin(), vertex_index), vertex_index,
                                      source, sink);

  for (size_t v = 0; v < n; ++v) {
    const uint8_t k = constraint[v];
    if (k == kCutTakeB)
      result.take_b[v] = 1;
    else if (k == kCutFree)
      result.take_b[v] = colour[size_t(node[v])] == boost::black_color ? 0 : 1;  // black = source tree
  }
  // Cost of the resulting seam, constrained pairs included.
  for_each_neighbour_pair(dims, strides, [&](size_t s, size_t t, int, const int*) {
    if (constraint[s] == kCutIgnore || constraint[t] == kCutIgnore) return;
    if (result.take_b[s] == result.take_b[t]) return;
    result.cost += double(diff(s)) + diff(t);  // plain Kwatra cost, comparable across options
    ++result.seam_pairs;
  });
  return result;
}

}  // namespace limner

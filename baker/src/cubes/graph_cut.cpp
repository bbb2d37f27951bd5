// Min-cut quilting of two equally sized blocks: Boykov-Kolmogorov max flow on a 6-connected grid
// over the free voxels only; constrained neighbours become terminal links.
// GCC 12 reports false maybe-uninitialized warnings inside Boost.Graph's edge iterators.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/boykov_kolmogorov_max_flow.hpp>

#include <cmath>
#include <vector>

#include "limner/cubes.h"

namespace limner {
namespace {

using Traits = boost::adjacency_list_traits<boost::vecS, boost::vecS, boost::directedS>;
using Graph = boost::adjacency_list<
    boost::vecS, boost::vecS, boost::directedS,
    boost::property<boost::vertex_index_t, long,
                    boost::property<boost::vertex_color_t, boost::default_color_type,
                                    boost::property<boost::vertex_distance_t, long,
                                                    boost::property<boost::vertex_predecessor_t, Traits::edge_descriptor>>>>,
    boost::property<boost::edge_capacity_t, double,
                    boost::property<boost::edge_residual_capacity_t, double,
                                    boost::property<boost::edge_reverse_t, Traits::edge_descriptor>>>>;

// |X(t) - X(s)| summed over channels, clamped central difference along `axis`.
float gradient(std::span<const float> x, const std::array<int, 3>& dims, int channels, size_t v, int axis,
               const int c[3]) {
  const size_t stride = axis == 0 ? 1 : axis == 1 ? size_t(dims[0]) : size_t(dims[0]) * dims[1];
  const size_t lo = c[axis] > 0 ? v - stride : v, hi = c[axis] + 1 < dims[axis] ? v + stride : v;
  float g = 0;
  for (int k = 0; k < channels; ++k) g += std::fabs(x[hi * channels + k] - x[lo * channels + k]);
  return g;
}

}  // namespace

CutResult graph_cut(std::span<const float> a, std::span<const float> b, std::array<int, 3> dims, int channels,
                    std::span<const uint8_t> constraint, bool gradient_normalised) {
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

  Graph g(size_t(free_count) + 2);
  const long source = free_count, sink = free_count + 1;  // source side = A, sink side = B
  auto capacity = boost::get(boost::edge_capacity, g);
  auto reverse = boost::get(boost::edge_reverse, g);
  std::vector<double> to_source(size_t(free_count), 0.0), to_sink(size_t(free_count), 0.0);
  auto add_pair = [&](long u, long w, double cap_uw, double cap_wu) {
    auto e1 = boost::add_edge(size_t(u), size_t(w), g).first;
    auto e2 = boost::add_edge(size_t(w), size_t(u), g).first;
    capacity[e1] = cap_uw;
    capacity[e2] = cap_wu;
    reverse[e1] = e2;
    reverse[e2] = e1;
  };

  const size_t strides[3] = {1, size_t(dims[0]), size_t(dims[0]) * dims[1]};
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const int cs[3] = {x, y, z};
        const size_t s = x + strides[1] * y + strides[2] * z;
        for (int axis = 0; axis < 3; ++axis) {
          if (cs[axis] + 1 >= dims[axis]) continue;
          const size_t t = s + strides[axis];
          const uint8_t ks = constraint[s], kt = constraint[t];
          if (ks == kCutIgnore || kt == kCutIgnore) continue;
          if (ks != kCutFree && kt != kCutFree) continue;  // fixed pairs: counted in the cost below
          int ct[3] = {x, y, z};
          ++ct[axis];
          const double w = pair_cost(s, t, axis, cs, ct);
          if (ks == kCutFree && kt == kCutFree) {
            add_pair(node[s], node[t], w, w);
          } else {
            const size_t f = ks == kCutFree ? s : t;
            const uint8_t other = ks == kCutFree ? kt : ks;
            (other == kCutKeepA ? to_source : to_sink)[size_t(node[f])] += w;
          }
        }
      }
  for (long v = 0; v < free_count; ++v) {
    if (to_source[size_t(v)] > 0) add_pair(source, v, to_source[size_t(v)], 0.0);
    if (to_sink[size_t(v)] > 0) add_pair(v, sink, to_sink[size_t(v)], 0.0);
  }
  if (free_count > 0) boost::boykov_kolmogorov_max_flow(g, size_t(source), size_t(sink));

  auto color = boost::get(boost::vertex_color, g);
  for (size_t v = 0; v < n; ++v) {
    const uint8_t k = constraint[v];
    if (k == kCutTakeB) result.take_b[v] = 1;
    else if (k == kCutFree)
      result.take_b[v] = boost::get(color, size_t(node[v])) == boost::black_color ? 0 : 1;  // black = source tree
  }
  // Cost of the resulting seam, constrained pairs included.
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) {
        const int cs[3] = {x, y, z};
        const size_t s = x + strides[1] * y + strides[2] * z;
        for (int axis = 0; axis < 3; ++axis) {
          if (cs[axis] + 1 >= dims[axis]) continue;
          const size_t t = s + strides[axis];
          if (constraint[s] == kCutIgnore || constraint[t] == kCutIgnore) continue;
          if (result.take_b[s] == result.take_b[t]) continue;
          (void)cs;
          result.cost += double(diff(s)) + diff(t);  // plain Kwatra cost, comparable across options
          ++result.seam_pairs;
        }
      }
  return result;
}

}  // namespace limner

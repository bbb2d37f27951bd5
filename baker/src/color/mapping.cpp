// Mapping source clusters to example clusters by area (paper Eq. 1).
// N_s = N_e: exhaustive over permutations for N <= 8, greedy sorted matching beyond. For this
// squared error the sorted matching is in fact optimal (rearrangement inequality), which the tests
// check against the exhaustive search.
// N_s > N_e: the source clusters are merged into N_e groups. Every set partition into N_e groups is
// tried (restricted-growth enumeration) while their number (a Stirling number of the second kind)
// is at most kMaxPartitions, each scored with the sorted matching; ties go to the partition whose
// merged clusters are closest in colour. Beyond that, the two source groups nearest in colour
// (mean distance normalised by the channel ranges) are merged repeatedly until N_e remain.
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numeric>

#include "limner/color_transfer.h"

namespace limner {
namespace {

constexpr double kMaxPartitions = 2e6;

struct OneToOne {
  std::vector<int> to_example;  // merged-source index -> example index
  double error = 0;
};

OneToOne sorted_matching(std::span<const double> s, std::span<const float> e) {
  const size_t n = s.size();
  std::vector<int> si(n), ei(n);
  std::iota(si.begin(), si.end(), 0);
  std::iota(ei.begin(), ei.end(), 0);
  std::stable_sort(si.begin(), si.end(), [&](int a, int b) { return s[a] < s[b]; });
  std::stable_sort(ei.begin(), ei.end(), [&](int a, int b) { return e[a] < e[b]; });
  OneToOne r;
  r.to_example.resize(n);
  for (size_t i = 0; i < n; ++i) {
    r.to_example[si[i]] = ei[i];
    const double d = s[si[i]] - e[ei[i]];
    r.error += d * d;
  }
  return r;
}

OneToOne exhaustive_matching(std::span<const double> s, std::span<const float> e) {
  std::vector<int> perm(s.size());
  std::iota(perm.begin(), perm.end(), 0);
  OneToOne best;
  best.error = std::numeric_limits<double>::infinity();
  do {
    double error = 0;
    for (size_t i = 0; i < s.size(); ++i) {
      const double d = s[i] - e[perm[i]];
      error += d * d;
    }
    if (error < best.error - 1e-15) best.error = error, best.to_example = perm;
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

double stirling2(int n, int k) {
  std::vector<std::vector<double>> t(n + 1, std::vector<double>(k + 1, 0.0));
  t[0][0] = 1;
  for (int i = 1; i <= n; ++i)
    for (int j = 1; j <= std::min(i, k); ++j) t[i][j] = j * t[i - 1][j] + t[i - 1][j - 1];
  return t[n][k];
}

// Colour spread of a grouping: area-weighted squared distance of each source cluster to its
// group's area-weighted mean, channels normalised by `scale`.
double colour_spread(const std::vector<int>& group_of, int groups, std::span<const ColorCluster> clusters,
                     std::span<const float> areas, const std::array<double, 3>& scale) {
  if (clusters.empty()) return 0;
  std::vector<double> mean(groups * 3, 0.0), weight(groups, 0.0);
  for (size_t i = 0; i < group_of.size(); ++i) {
    weight[group_of[i]] += areas[i];
    for (int j = 0; j < 3; ++j) mean[group_of[i] * 3 + j] += areas[i] * clusters[i].mean[j] / scale[j];
  }
  double spread = 0;
  for (size_t i = 0; i < group_of.size(); ++i)
    for (int j = 0; j < 3; ++j) {
      const int g = group_of[i];
      const double d = clusters[i].mean[j] / scale[j] - mean[g * 3 + j] / std::max(weight[g], 1e-30);
      spread += areas[i] * d * d;
    }
  return spread;
}

ClusterMapping build(const std::vector<int>& group_of, const OneToOne& match, int example_count, double error,
                     std::string search) {
  ClusterMapping m;
  m.groups.assign(example_count, {});
  m.source_to_example.resize(group_of.size());
  for (size_t i = 0; i < group_of.size(); ++i) {
    const int e = match.to_example[group_of[i]];
    m.source_to_example[i] = e;
    m.groups[e].push_back(static_cast<int>(i));
  }
  m.error = error;
  m.search = std::move(search);
  return m;
}

}  // namespace

Result<ClusterMapping> map_clusters(std::span<const float> source_areas, std::span<const float> example_areas,
                                    std::span<const ColorCluster> source_clusters) {
  const int ns = static_cast<int>(source_areas.size()), ne = static_cast<int>(example_areas.size());
  if (ne < 1 || ns < ne)
    return make_error(Errc::invalid_argument, "mapping needs at least as many source clusters (" + std::to_string(ns) +
                                                  ") as example clusters (" + std::to_string(ne) +
                                                  "), and one or more");
  if (!source_clusters.empty() && static_cast<int>(source_clusters.size()) != ns)
    return make_error(Errc::invalid_argument, "mapping: source cluster list does not match the areas");
  std::array<double, 3> scale{1, 1, 1};
  if (!source_clusters.empty())
    for (int j = 0; j < 3; ++j) {
      double lo = 1e30, hi = -1e30;
      for (const auto& c : source_clusters) lo = std::min<double>(lo, c.mean[j]), hi = std::max<double>(hi, c.mean[j]);
      scale[j] = std::max(hi - lo, 1e-6);
    }

  if (ns == ne) {
    std::vector<double> s(source_areas.begin(), source_areas.end());
    std::vector<int> identity(ns);
    std::iota(identity.begin(), identity.end(), 0);
    if (ns <= 8) {
      const OneToOne match = exhaustive_matching(s, example_areas);
      return build(identity, match, ne, match.error, "exhaustive");
    }
    const OneToOne match = sorted_matching(s, example_areas);
    return build(identity, match, ne, match.error, "greedy-sorted");
  }

  if (stirling2(ns, ne) <= kMaxPartitions) {
    // Restricted growth strings: a[0] = 0, a[i] <= 1 + max(a[0..i-1]); exactly ne distinct values.
    std::vector<int> a(ns, 0), best_group;
    OneToOne best_match;
    double best_error = std::numeric_limits<double>::infinity(), best_spread = best_error;
    std::vector<double> merged(ne);
    // Recursive enumeration over all restricted growth strings, pruned to those reaching ne groups.
    std::function<void(int, int)> visit = [&](int i, int used) {
      if (ns - i < ne - used) return;  // not enough elements left to open the remaining groups
      if (i == ns) {
        if (used != ne) return;
        std::fill(merged.begin(), merged.end(), 0.0);
        for (int k = 0; k < ns; ++k) merged[a[k]] += source_areas[k];
        OneToOne match = sorted_matching(merged, example_areas);
        if (match.error < best_error - 1e-12) {
          best_error = match.error, best_match = std::move(match), best_group = a;
          best_spread = colour_spread(a, ne, source_clusters, source_areas, scale);
        } else if (match.error < best_error + 1e-12) {
          const double spread = colour_spread(a, ne, source_clusters, source_areas, scale);
          if (spread < best_spread) best_spread = spread, best_match = std::move(match), best_group = a;
        }
        return;
      }
      for (int g = 0; g <= std::min(used, ne - 1); ++g) {
        a[i] = g;
        visit(i + 1, std::max(used, g + 1));
      }
    };
    a[0] = 0;
    visit(1, 1);
    return build(best_group, best_match, ne, best_error, "partitions");
  }

  // Too many partitions: merge the two groups nearest in colour until ne remain.
  std::vector<int> group_of(ns);
  std::iota(group_of.begin(), group_of.end(), 0);
  std::vector<std::array<double, 4>> groups(ns);  // normalised mean l, a, b and area
  for (int i = 0; i < ns; ++i) {
    for (int j = 0; j < 3; ++j)
      groups[i][j] = source_clusters.empty() ? source_areas[i] : source_clusters[i].mean[j] / scale[j];
    groups[i][3] = source_areas[i];
  }
  std::vector<bool> alive(ns, true);
  for (int remaining = ns; remaining > ne; --remaining) {
    int ba = -1, bb = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int x = 0; x < ns; ++x)
      for (int y = x + 1; y < ns; ++y) {
        if (!alive[x] || !alive[y]) continue;
        double d = 0;
        for (int j = 0; j < 3; ++j) d += (groups[x][j] - groups[y][j]) * (groups[x][j] - groups[y][j]);
        if (d < best) best = d, ba = x, bb = y;
      }
    const double wa = groups[ba][3], wb = groups[bb][3], w = std::max(wa + wb, 1e-30);
    for (int j = 0; j < 3; ++j) groups[ba][j] = (groups[ba][j] * wa + groups[bb][j] * wb) / w;
    groups[ba][3] = wa + wb;
    alive[bb] = false;
    for (int& g : group_of)
      if (g == bb) g = ba;
  }
  // Renumber the surviving groups 0..ne-1.
  std::vector<int> renumber(ns, -1);
  int next = 0;
  for (int i = 0; i < ns; ++i)
    if (alive[i]) renumber[i] = next++;
  std::vector<double> merged(ne, 0.0);
  for (int i = 0; i < ns; ++i) {
    group_of[i] = renumber[group_of[i]];
    merged[group_of[i]] += source_areas[i];
  }
  const OneToOne match = sorted_matching(merged, example_areas);
  return build(group_of, match, ne, match.error, "nearest-colour-merge");
}

}  // namespace limner

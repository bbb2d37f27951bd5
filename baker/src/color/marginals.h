// Per-channel monotone remapping of the Eq. 3 output onto the example's distribution
// (histogram matching of the three l-alpha-beta marginals). See docs/color.md, "Marginals".
#pragma once

#include <array>
#include <span>
#include <vector>

#include "limner/color_transfer.h"

namespace limner::color {

// Piecewise-linear, non-decreasing map per channel: knots `from` (strictly increasing) -> `to`.
// Beyond the end knots it is constant, so the output stays within the example's range.
struct MarginalMap {
  std::array<std::vector<float>, 3> from, to;
  bool empty() const { return from[0].empty(); }
  Lab apply(const Lab& c) const;
};

// From samples of the Eq. 3 output and of the example (both n * 3 floats, l-alpha-beta): the
// knots are `knots` equal-probability quantiles of each; equal output quantiles (a plateau: many
// voxels of one source value) are merged and map to the median of their example quantiles,
// the single colour nearest (in W1) to the share of the example they stand for.
MarginalMap match_marginals(std::span<const float> output_lab, std::span<const float> example_lab, int knots = 1024);

}  // namespace limner::color

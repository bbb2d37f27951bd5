// The example's pyramid levels as solid synthesis searches them: neighbourhood vectors reduced by
// PCA, a k-d tree, and the k-coherence sets (Tong et al. 2002) that make the search local.
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

#include "solid/solid_internal.h"

namespace limner::solid {

ColourHistogram colour_histogram(const float* values, size_t count, int stride) {
  ColourHistogram h{};
  for (size_t i = 0; i < count; ++i)
    for (int c = 0; c < kColour; ++c) {
      const int b = std::clamp(int(values[i * size_t(stride) + size_t(c)] * kHistogramBins), 0, kHistogramBins - 1);
      h[size_t(c * kHistogramBins + b)] += 1.0f;
    }
  for (float& v : h) v *= float(kHistogramBins) / float(std::max<size_t>(1, count));
  return h;
}

Plane half_plane(const Plane& p) {
  Plane h;
  h.width = p.width / 2, h.height = p.height / 2, h.channels = p.channels;
  h.values.resize(size_t(h.width) * size_t(h.height) * size_t(h.channels));
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x)
      for (int c = 0; c < h.channels; ++c)
        h.values[(size_t(y) * size_t(h.width) + size_t(x)) * size_t(h.channels) + size_t(c)] =
            0.25f * (p.at(2 * x, 2 * y)[c] + p.at(2 * x + 1, 2 * y)[c] + p.at(2 * x, 2 * y + 1)[c] +
                     p.at(2 * x + 1, 2 * y + 1)[c]);
  return h;
}

std::vector<uint8_t> half_mask(const std::vector<uint8_t>& mask, int width, int height) {
  if (mask.empty()) return {};
  const int w = width / 2, h = height / 2;
  std::vector<uint8_t> out(size_t(w) * size_t(h));
  auto at = [&](int x, int y) { return mask[size_t(y) * size_t(width) + size_t(x)] != 0; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out[size_t(y) * size_t(w) + size_t(x)] =
          at(2 * x, 2 * y) && at(2 * x + 1, 2 * y) && at(2 * x, 2 * y + 1) && at(2 * x + 1, 2 * y + 1);
  return out;
}

int ExampleLevel::tree_dims() const {
  const int guided = guide.width ? 1 : 0;
  return std::min(dims - guided, kTreeDims) + guided;
}

void ExampleLevel::tree_vector(const float* full, float* out) const {
  const int t = tree_dims(), guided = guide.width ? 1 : 0;
  std::copy_n(full, t - guided, out);
  if (guided) out[t - 1] = full[dims - 1];
}

void ExampleLevel::make_vector(const float* raw, float guide_value, float* out) const {
  projection.project(raw, out);
  if (guide.width) out[dims - 1] = guide_scale * guide_value;
}

namespace {

// Centres whose whole neighbourhood lies in the image (and in the mask).
void find_centres(ExampleLevel& e, const std::vector<uint8_t>& mask) {
  const int h = e.neighbourhood / 2, W = e.colour.width, H = e.colour.height;
  e.centre_of_pixel.assign(size_t(W) * size_t(H), -1);
  for (int y = h; y < H - h; ++y)
    for (int x = h; x < W - h; ++x) {
      bool in = true;
      if (!mask.empty())
        for (int j = -h; j <= h && in; ++j)
          for (int i = -h; i <= h && in; ++i) in = mask[size_t(y + j) * size_t(W) + size_t(x + i)] != 0;
      if (!in) continue;
      e.centre_of_pixel[size_t(y) * size_t(W) + size_t(x)] = int32_t(e.centres.size());
      e.centres.push_back(uint32_t(y * W + x));
    }
}

// The guide weighs as much as the colour neighbourhood (times `weight`): its spread times the
// scale equals the spread of the kept colour dimensions.
float guide_scale_for(const ExampleLevel& e, std::span<const float> vectors, int pca_dims, float weight) {
  double colour = 0;
  for (size_t k = 0; k < e.centres.size(); ++k)
    for (int d = 0; d < pca_dims; ++d)
      colour += double(vectors[k * size_t(e.dims) + size_t(d)]) * vectors[k * size_t(e.dims) + size_t(d)];
  colour /= double(e.centres.size());
  double m = 0, m2 = 0;
  for (uint32_t c : e.centres) m += e.guide.values[c], m2 += double(e.guide.values[c]) * e.guide.values[c];
  m /= double(e.centres.size());
  const double variance = std::max(1e-12, m2 / double(e.centres.size()) - m * m);
  return float(std::sqrt(weight * colour / variance));
}

}  // namespace

std::unique_ptr<ExampleLevel> make_example_level(LevelInput in, int neighbourhood, int pca_dims, float guide_weight,
                                                 std::string& error) {
  auto e = std::make_unique<ExampleLevel>();
  e->colour = std::move(in.colour), e->guide = std::move(in.guide), e->neighbourhood = neighbourhood;
  find_centres(*e, in.mask);
  const int n = neighbourhood, W = e->colour.width;
  if (e->centres.size() < size_t(4 * kCoherentSet)) {
    error = "the example has too few " + std::to_string(n) + "x" + std::to_string(n) + " neighbourhoods at " +
            std::to_string(W) + "x" + std::to_string(e->colour.height) + " pixels (" +
            std::to_string(e->centres.size()) + ")";
    return nullptr;
  }
  const int raw_dims = n * n * kColour;
  const size_t count = e->centres.size();
  std::vector<float> raw(count * size_t(raw_dims));
  tbb::parallel_for(size_t(0), count, [&](size_t k) {
    const int x = int(e->centres[k] % uint32_t(W)), y = int(e->centres[k] / uint32_t(W));
    gather_neighbourhood(
        n, [&](int i, int j) { return e->colour.at(x + i, y + j); }, raw.data() + k * size_t(raw_dims));
  });
  e->projection = fit_projection(raw, raw_dims, pca_dims);
  const int D = e->projection.output_dims, guided = e->guide.width ? 1 : 0;
  e->dims = D + guided;
  e->vectors.assign(count * size_t(e->dims), 0.0f);
  tbb::parallel_for(size_t(0), count, [&](size_t k) {
    e->projection.project(raw.data() + k * size_t(raw_dims), e->vectors.data() + k * size_t(e->dims));
  });
  if (guided) {
    e->guide_scale = guide_scale_for(*e, e->vectors, D, guide_weight);
    for (size_t k = 0; k < count; ++k)
      e->vectors[k * size_t(e->dims) + size_t(D)] = e->guide_scale * e->guide.values[e->centres[k]];
  }
  const int T = e->tree_dims();
  std::vector<float> tree_points(count * size_t(T));
  for (size_t k = 0; k < count; ++k)
    e->tree_vector(e->vectors.data() + k * size_t(e->dims), tree_points.data() + k * size_t(T));
  e->tree = std::make_unique<NearestIndex>(tree_points, T);
  // k-coherence: each centre's most similar centres (itself first), found through the tree.
  e->coherent.assign(count * size_t(kCoherentSet), 0);
  tbb::parallel_for(size_t(0), count, [&](size_t k) {
    uint32_t found[kCoherentSet];
    float d2[kCoherentSet];
    const size_t got = e->tree->nearest_k(tree_points.data() + k * size_t(T), kCoherentSet, found, d2);
    uint32_t* out = e->coherent.data() + k * size_t(kCoherentSet);
    out[0] = uint32_t(k);
    size_t next = 1;
    for (size_t f = 0; f < got && next < size_t(kCoherentSet); ++f)
      if (found[f] != k) out[next++] = found[f];
    for (; next < size_t(kCoherentSet); ++next) out[next] = uint32_t(k);
  });
  e->histogram = colour_histogram(e->colour.values.data(), size_t(W) * size_t(e->colour.height), kColour);
  return e;
}

}  // namespace limner::solid

// Wang cube synthesis by graph-cut quilting (paper section 4), composition of textures of any
// size from a cube set and a tiling, seam metrics, and the cube atlas / cube pack helpers.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "limner/pack_format.h"
#include "limner/result.h"
#include "limner/tiling.h"
#include "limner/volume.h"

namespace limner {

// How continuity along cube edges is obtained (paper 4.2).
enum class EdgeMode : uint8_t {
  volumes,  // edge volumes per direction rewrite the edge regions of every face volume (default)
  factor,   // face volumes chosen to minimise E_s = p_i E_i + p_e E_e
  none,     // face volumes only: edges are discontinuous
};
const char* edge_mode_name(EdgeMode mode);
Result<EdgeMode> parse_edge_mode(std::string_view name);  // "volumes" | "factor" | "none"

// Bumped whenever a change to the synthesis, the atlas or the colour transfer changes the cubes a
// recipe bakes to: part of every object's input hash, so a rebake does not reuse older cubes.
// 2: thin forced regions, distinct blocks, seam fusion, gutters, subsampled examples.
// 4: "auto" guides the solid where the scan has contrast, instead of recolouring the scan.
// 5: scan samples resampled to cubic voxels for the metric lookup.
inline constexpr int kCubeAlgorithmsVersion = 5;

struct CubeSynthesisOptions {
  int cube_size = 16;  // C: cube edge in voxels, >= 4, <= half the sample on each axis
  uint64_t seed = 1;
  EdgeMode edges = EdgeMode::volumes;
  float sharpen = 0.0f;                   // unsharp-mask amount (0 = off); keeps each cube's mean
  int max_iterations = 4;                 // synthesis rounds: cubes over the threshold get a new base block
  int block_candidates = 32;              // distinct random blocks compared per base block; the best is kept
  float error_threshold = 1.1f;           // a cube is done once its cut error is at most this times the
                                          // first round's median cut error
  bool gradient_normalised_cost = false;  // Kwatra cost divided by the gradient magnitudes
  int colours = 2;                        // colours per axis (k); k^4 cubes
  float band_depth = 3.0f;                // deepest (voxels below the face layer) a face volume may reach
  float reach_penalty = 0.0f;             // cost per pasted voxel outside forced regions, in units of the
                                          // sample's mean neighbour difference: keeps shared texture thin
  bool fuse_seams = true;                 // gradient-domain fusion after every cut (forced voxels kept)
  int factor_trials = 4;                  // EdgeMode::factor: face volume sets tried
  int factor_candidates = 12;             // EdgeMode::factor: candidate blocks per face volume
};

// Synthesised cubes. Texels are float, `channels` interleaved (1 scalar, 3 RGB in [0,1]),
// cube-major: cube i occupies [i * C^3 * channels, (i + 1) * C^3 * channels), x fastest inside.
struct CubeSet {
  int cube_size = 0;
  int channels = 1;
  int colours = 2;
  float value_min = 0.0f, value_max = 1.0f;  // range of the sample (scalar sets map it to 0..255)
  std::vector<float> texels;

  int cube_count() const { return int(pack::cube_count(uint32_t(colours))); }
  size_t cube_voxels() const { return size_t(cube_size) * cube_size * cube_size; }
  const float* cube(int i) const { return texels.data() + size_t(i) * cube_voxels() * channels; }
  float* cube(int i) { return texels.data() + size_t(i) * cube_voxels() * channels; }
};

struct CubeReport {
  double seconds_total = 0, seconds_face_volumes = 0, seconds_edge_volumes = 0, seconds_cubes = 0, seconds_sharpen = 0;
  int graph_cuts = 0;                  // max-flow problems solved
  int attempts = 0;                    // cube synthesis attempts, all cubes
  double cut_error = 0;                // E_i: mean normalised cut cost per cut voxel pair (kept cubes)
  double edge_error = 0;               // E_e: mean normalised mismatch of face volumes along edges
  double weighted_error = 0;           // E_s = p_i E_i + p_e E_e
  std::vector<double> cube_cut_error;  // per cube, normalised
  int rounds = 0;                      // synthesis rounds run (1 + rounds with cubes over the threshold)
  int cubes_over_threshold = 0;        // cubes whose best error stayed above the threshold
  double error_threshold = 0;          // the threshold in cut-error units (options x first median)
  double base_overlap_max = 0;         // largest overlap (voxel fraction) of two cubes' base blocks
  std::vector<std::array<int64_t, 3>> base_block_origins;   // per cube
  std::vector<std::array<int64_t, 3>> face_volume_origins;  // axis-major: axis * k + colour
  std::vector<std::array<int64_t, 3>> edge_volume_origins;  // line directions x, y, z, then the corner volume
};

// Synthesises the k^4 cubes from a sample (scalar or RGB). Deterministic for a seed whatever
// the thread count. Errors: cube size < 4, sample smaller than two cubes on an axis, bad channels.
Result<CubeSet> synthesize_cubes(const Volume& sample, const CubeSynthesisOptions& options,
                                 CubeReport* report = nullptr);

// Baseline without quilting: every cube is a random block of the sample.
Result<CubeSet> naive_cubes(const Volume& sample, int cube_size, int colours, uint64_t seed);

// Unsharp mask inside each cube (3x3x3 box blur), then each cube's mean is restored;
// RGB is clamped to [0,1].
void sharpen_cubes(CubeSet& set, float amount);

// A tiling large enough for a texture of `size` voxels at `scale` voxels per cube edge.
Result<Tiling> tiling_for(std::array<int64_t, 3> size, float scale, uint32_t colours, uint64_t seed);

// Gathers a texture: voxel p lies in cell floor(p / scale); inside the cell it samples the cube
// trilinearly (clamped to the cube), so scale == cube_size copies texels exactly.
// Errors: size or scale not positive, tiling too small or of another colour count.
Result<Volume> compose(const CubeSet& set, const Tiling& tiling, std::array<int64_t, 3> size, float scale);
// The same into `out`, reusing its buffer when it already has the right size: repeated
// composition then costs no fresh pages (on this VM, first-touching 32 MiB alone takes ~0.14 s).
Status compose_into(const CubeSet& set, const Tiling& tiling, std::array<int64_t, 3> size, float scale, Volume& out);

// Seam ratios of a composed texture with cubes of `cube_voxels` voxels (1.0 = invisible seams).
// face: mean |difference| (summed over channels) of neighbouring voxels across cube boundary
//       planes (pairs next to an edge line excluded), divided by the same mean for neighbouring
//       voxels inside cubes;
// edge: the same for the cross-plane pairs next to a cube edge line (where 4 cubes meet), i.e.
//       whose voxels also touch a boundary plane of another axis.
struct SeamRatios {
  double face = 0, edge = 0;
  double inside_mean = 0, face_mean = 0, edge_mean = 0;
  int64_t inside_pairs = 0, face_pairs = 0, edge_pairs = 0;
};
SeamRatios measure_seams(const Volume& composed, int cube_voxels);

// Where a cube texture's defects could hide, measured as ../shared/tools/texture_probe does:
// - seams at EVERY offset o in 0..C-1 from the cube grid: mean |difference| of neighbour pairs
//   crossing planes at offset o (face: away from lines at offset o of the other axes; edge: next
//   to them) over the mean of all other pairs; 1.0 = invisible;
// - periodicity: Pearson autocorrelation of the channel mean at lags C and 2C, the largest over
//   the three axes (a non-periodic texture follows its sample's decay);
// - interior correlation: mean Pearson correlation over all pairs of cubes of their interiors
//   (the voxels off the face layers): near copies show as values near 1, random blocks ~0.03;
// - roughness: mean neighbour difference of the texture over the sample's (blurring seams away
//   shows as < 1, added seams as > 1).
struct TextureProbe {
  std::vector<double> face, edge;  // per offset
  double worst_face = 0, worst_edge = 0;
  double autocorrelation_c = 0, autocorrelation_2c = 0;
};
TextureProbe probe_texture(const Volume& composed, int cube_voxels);
// Largest autocorrelation over the axes at `lag`; 0 when no axis is longer than lag + 4.
double autocorrelation(const Volume& volume, int lag);
double interior_correlation(const CubeSet& set);
double mean_neighbour_difference(const Volume& volume);

// ---- Graph-cut building block (exposed for tests) ----
// Per-voxel constraint of a cut between block A (kept) and block B (pasted).
// kCutIgnore: keeps A and its pairs cost nothing (the voxel is overwritten later anyway).
enum CutConstraint : uint8_t { kCutFree = 0, kCutKeepA = 1, kCutTakeB = 2, kCutIgnore = 3 };
struct CutResult {
  std::vector<uint8_t> take_b;  // per voxel, 1 = comes from B
  double cost = 0;              // summed plain Kwatra cost of neighbour pairs with different sources
  int64_t seam_pairs = 0;       // number of such pairs
};
// Min cut (Boykov-Kolmogorov max flow) over a dims[0] x dims[1] x dims[2] block, 6-neighbourhood,
// cost M(s,t) = |A(s)-B(s)| + |A(t)-B(t)| summed over channels, optionally divided by the
// gradient magnitudes along the pair's axis (Kwatra et al. 2003). `b_cost` > 0 adds that cost for
// every free voxel that takes B (a unary term: it keeps pasted regions thin).
CutResult graph_cut(std::span<const float> a, std::span<const float> b, std::array<int, 3> dims, int channels,
                    std::span<const uint8_t> constraint, bool gradient_normalised, float b_cost = 0.0f);

// ---- Gutters ----
// In every tiling the texel just outside cube i across a face is the neighbour's face layer,
// which all cubes with that face colour share; across an edge or a corner it is the edge or
// corner voxel that every cube shares (synthesize_cubes keeps both true; tested). Texel t of
// cube i, each coordinate in [-1, C], shows texel `texel` of cube `cube`.
struct TexelSource {
  int cube = 0;
  std::array<int, 3> texel{};
};
TexelSource gutter_source(int cube, std::array<int, 3> t, int cube_size, int colours);
// gutter_source for every cube and each of the 27 directions, looked up once: for loops over
// many texels (atlas gutters, composition across cube faces).
class GutterTable {
 public:
  GutterTable(int cube_size, int colours);
  TexelSource operator()(int cube, std::array<int, 3> t) const;

 private:
  int C_;
  std::vector<int> beyond_;  // per cube, direction (dx + 3 dy + 9 dz, each 0 below, 1 inside, 2 above)
};

// ---- Atlas and cube packs: the one atlas codec (atlas.cpp) ----
// One cube set as the atlas stores it: RGBA8, cube-major (cube i at i * C^3 * 4), x fastest inside
// a cube. Carrying these bytes (not floats) makes rebake reuse and cubes_from exact.
struct CubeBlock {
  int cube_size = 0;
  int colours = 0;
  std::vector<uint8_t> rgba;
};
// RGB texels scaled from [0,1]; scalar texels map [value_min, value_max] to grey; alpha 255.
Result<CubeBlock> quantize_cubes(const CubeSet& set);
// Back as an RGB CubeSet (channels 3, values / 255).
CubeSet dequantize_cubes(const CubeBlock& block);
// RGBA8 atlas of 4S x 4S x (sets * L * S) texels, cube placement by pack::atlas_slot (L layers
// per set, L = pack::atlas_layers(colours)); all blocks must share `colours`; cube_size + 2 gutter
// <= slot_size. A cube fills [G, G+C)^3 of its slot, with its gutter (gutter_source) around it
// when G = 1; the rest of the slot is 0 (SPEC.md).
Result<std::vector<uint8_t>> assemble_atlas(std::span<const CubeBlock* const> blocks, int slot_size, int gutter);
std::array<uint32_t, 3> atlas_dims(int set_count, int slot_size, int colours);
// Set `set` of an atlas of those dims.
Result<CubeBlock> extract_atlas_set(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot_size,
                                    int colours, int set, int cube_size, int gutter);
// The same for CubeSets: quantize_cubes + assemble_atlas, extract_atlas_set + dequantize_cubes.
Result<std::vector<uint8_t>> pack_atlas_rgba8(std::span<const CubeSet* const> sets, int slot_size, int gutter = 1);
Result<CubeSet> unpack_atlas_set(std::span<const uint8_t> atlas, std::array<uint32_t, 3> dims, int slot_size,
                                 int colours, int set, int cube_size, int gutter = 1);

// A cube pack: ATLS (one set), TILE, OBJS (one object with kObjectHasCubes), META (JSON).
struct CubePack {
  CubeSet set;  // as unpacked from the atlas (RGB), or exact floats when META holds them
  Tiling tiling;
  pack::ObjectParams object{};
  std::string meta_json;
};
// Writes atomically through PackWriter. `meta_json` must be a JSON object; the scalar value range
// and the channel count are recorded in it so read_cube_pack can restore scalar sets.
Status write_cube_pack(const std::string& path, const CubeSet& set, const Tiling& tiling, std::string_view object_name,
                       float render_scale, const std::string& meta_json);
Result<CubePack> read_cube_pack(const std::string& path);

}  // namespace limner

// limner-bake cubes / compose / tile: Wang cube synthesis (paper section 4), texture
// composition from a cube pack, and tilings as label volumes for inspection.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <sstream>

#include "cli_common.h"
#include "limner/cubes.h"
#include "limner/temp_file.h"
#include "limner/tiling.h"
#include "limner/volume.h"
#include "small_helpers.h"

namespace limner::cli {
namespace {

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

// Parses "a,b,c[,...]" into exactly `n` integers.
Result<std::vector<int64_t>> parse_ints(const std::string& text, size_t n, const std::string& option) {
  std::vector<int64_t> v;
  std::istringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stoll(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      return make_error(Errc::invalid_argument, option + ": '" + part + "' is not an integer");
    }
  }
  if (v.size() != n)
    return make_error(Errc::invalid_argument,
                      option + " needs " + std::to_string(n) + " comma-separated integers, got '" + text + "'");
  return v;
}

Result<std::array<int64_t, 3>> parse_dims(const std::string& text, const std::string& option) {
  auto v = parse_ints(text, 3, option);
  if (!v) return std::move(v).error();
  for (int64_t d : *v)
    if (d <= 0 || d > 65535 * 64)
      return make_error(Errc::invalid_argument, option + " must be positive on every axis, got '" + text + "'");
  return std::array<int64_t, 3>{(*v)[0], (*v)[1], (*v)[2]};
}

// ---- cubes ----
struct CubesArgs {
  std::string sample, box, edges = "volumes", out, report, tiling = "16,16,16";
  int cube = 16, colours = 2, iterations = CubeSynthesisOptions{}.max_iterations,
      candidates = CubeSynthesisOptions{}.block_candidates;
  uint64_t seed = 1;
  float sharpen = 0.0f, threshold = CubeSynthesisOptions{}.error_threshold, scale = 0.0f,
        band = CubeSynthesisOptions{}.band_depth, reach_penalty = CubeSynthesisOptions{}.reach_penalty;
  bool gradient_cost = false, no_fusion = false;
};

int run_cubes(const CubesArgs& a) {
  const auto t0 = SteadyClock::now();
  auto edges = parse_edge_mode(a.edges);
  if (!edges) return fail(edges.error());
  if (a.cube < 4)
    return fail(make_error(Errc::invalid_argument, "--cube must be at least 4, got " + std::to_string(a.cube)));
  if (a.sharpen < 0) return fail(make_error(Errc::invalid_argument, "--sharpen must not be negative"));
  auto tiling_dims = parse_dims(a.tiling, "--tiling");
  if (!tiling_dims) return fail(tiling_dims.error());
  auto sample = read_volume(a.sample);
  if (!sample) return fail(sample.error());
  Volume vol = std::move(*sample);
  std::vector<int64_t> box_values;
  if (!a.box.empty()) {
    auto b = parse_ints(a.box, 6, "--box");
    if (!b) return fail(b.error());
    box_values = *b;
    Box box{{box_values[0], box_values[1], box_values[2]}, {box_values[3], box_values[4], box_values[5]}};
    for (size_t i = 0; i < 3; ++i)
      if (box.origin[i] < 0 || box.size[i] <= 0 || box.size[i] > vol.grid.dims[i] - box.origin[i])
        return fail(make_error(Errc::invalid_argument,
                               "--box " + a.box + " does not lie inside " + file_name(a.sample) + " (" +
                                   std::to_string(vol.grid.dims[0]) + "x" + std::to_string(vol.grid.dims[1]) + "x" +
                                   std::to_string(vol.grid.dims[2]) + ")"));
    vol = crop(vol, box);
  }
  for (size_t i = 0; i < 3; ++i)
    if (vol.grid.dims[i] < 2 * int64_t(a.cube))
      return fail(make_error(Errc::invalid_argument,
                             file_name(a.sample) + ": sample " + std::to_string(vol.grid.dims[0]) + "x" +
                                 std::to_string(vol.grid.dims[1]) + "x" + std::to_string(vol.grid.dims[2]) +
                                 " is smaller than two cubes of " + std::to_string(a.cube) + " on an axis"));

  CubeSynthesisOptions o;
  o.cube_size = a.cube;
  o.seed = a.seed;
  o.edges = *edges;
  o.sharpen = a.sharpen;
  o.colours = a.colours;
  o.max_iterations = a.iterations;
  o.block_candidates = a.candidates;
  o.error_threshold = a.threshold;
  o.gradient_normalised_cost = a.gradient_cost;
  o.band_depth = a.band;
  o.reach_penalty = a.reach_penalty;
  o.fuse_seams = !a.no_fusion;
  CubeReport rep;
  auto set = synthesize_cubes(vol, o, &rep);
  if (!set) return fail(make_error(set.error().code, file_name(a.sample) + ": " + set.error().message));
  auto tiling = make_tiling({uint32_t((*tiling_dims)[0]), uint32_t((*tiling_dims)[1]), uint32_t((*tiling_dims)[2])},
                            uint32_t(a.colours), a.seed);
  if (!tiling) return fail(tiling.error());

  // Seam figures on a texture of 8^3 cubes composed with the stored tiling's seed.
  const auto tm = SteadyClock::now();
  auto check_tiling = make_tiling({8, 8, 8}, uint32_t(a.colours), a.seed);
  const int64_t n = 8 * int64_t(a.cube);
  auto texture = compose(*set, *check_tiling, {n, n, n}, float(a.cube));
  if (!texture) return fail(texture.error());
  const SeamRatios seams = measure_seams(*texture, a.cube);
  const TextureProbe probe = probe_texture(*texture, a.cube);
  const double sample_ac[2] = {autocorrelation(vol, a.cube), autocorrelation(vol, 2 * a.cube)};
  const double interior = interior_correlation(*set);
  const double roughness = mean_neighbour_difference(*texture) / std::max(1e-12, mean_neighbour_difference(vol));
  const double seconds_seams = seconds_since(tm);

  const float scale = a.scale > 0 ? a.scale : float(a.cube);
  nlohmann::json meta;
  meta["tool"] = version_string();
  meta["kind"] = "wang-cubes";
  meta["sample"] = {{"file", file_name(a.sample)},
                    {"dims", {vol.grid.dims[0], vol.grid.dims[1], vol.grid.dims[2]}},
                    {"channels", vol.channels}};
  if (!box_values.empty()) meta["sample"]["box"] = box_values;
  meta["settings"] = {{"cube", a.cube},
                      {"seed", a.seed},
                      {"edges", a.edges},
                      {"sharpen", a.sharpen},
                      {"colours", a.colours},
                      {"iterations", a.iterations},
                      {"candidates", a.candidates},
                      {"threshold", a.threshold},
                      {"gradient_cost", a.gradient_cost},
                      {"band", a.band},
                      {"reach_penalty", a.reach_penalty},
                      {"fusion", !a.no_fusion}};
  meta["timings_s"] = {{"total_synthesis", rep.seconds_total},     {"face_volumes", rep.seconds_face_volumes},
                       {"edge_volumes", rep.seconds_edge_volumes}, {"cubes", rep.seconds_cubes},
                       {"sharpen", rep.seconds_sharpen},           {"seam_check", seconds_seams}};
  meta["errors"] = {{"cut_error", rep.cut_error},           {"edge_error", rep.edge_error},
                    {"weighted_error", rep.weighted_error}, {"cube_cut_error", rep.cube_cut_error},
                    {"graph_cuts", rep.graph_cuts},         {"attempts", rep.attempts}};
  meta["seams"] = {{"face_ratio", seams.face},     {"edge_ratio", seams.edge},     {"inside_mean", seams.inside_mean},
                   {"face_mean", seams.face_mean}, {"edge_mean", seams.edge_mean}, {"check_cubes", {8, 8, 8}}};
  meta["probe"] = {
      {"face_by_offset", probe.face},
      {"edge_by_offset", probe.edge},
      {"worst_face", probe.worst_face},
      {"worst_edge", probe.worst_edge},
      {"autocorrelation", {probe.autocorrelation_c, probe.autocorrelation_2c}},
      {"sample_autocorrelation", {sample_ac[0], sample_ac[1]}},
      {"autocorrelation_excess", {probe.autocorrelation_c - sample_ac[0], probe.autocorrelation_2c - sample_ac[1]}},
      {"interior_correlation", interior},
      {"roughness", roughness},
      {"base_overlap_max", rep.base_overlap_max},
      {"rounds", rep.rounds},
      {"cubes_over_threshold", rep.cubes_over_threshold},
      {"error_threshold", rep.error_threshold}};
  nlohmann::json origins = nlohmann::json::array();
  for (const auto& org : rep.face_volume_origins) origins.push_back({org[0], org[1], org[2]});
  meta["face_volume_origins"] = origins;
  nlohmann::json eorigins = nlohmann::json::array();
  for (const auto& org : rep.edge_volume_origins) eorigins.push_back({org[0], org[1], org[2]});
  meta["edge_volume_origins"] = eorigins;

  // The report is committed only after the pack, so a failed pack leaves neither behind.
  std::optional<TempFile> report;
  if (!a.report.empty()) {
    nlohmann::json j = meta;
    j["out"] = a.out;
    auto staged = stage_file(a.report, j.dump(2) + "\n");
    if (!staged) return fail(staged.error());
    report = std::move(*staged);
  }
  const std::string name = std::filesystem::path(a.sample).stem().stem().string();
  if (Status st = write_cube_pack(a.out, *set, *tiling, name, scale, meta.dump()); !st) return fail(st.error());
  if (report)
    if (Status st = report->commit(); !st) return fail(st.error());
  const double total = seconds_since(t0);
  std::printf("cubes: %d cubes of %d^3 (%s edges) in %.3f s -> %s (%.2f s)\n", set->cube_count(), a.cube,
              a.edges.c_str(), rep.seconds_total, a.out.c_str(), total);
  std::printf(
      "  seams at every offset: worst face %.2f, worst edge %.2f; autocorrelation excess at C %+.2f, 2C %+.2f; "
      "interior correlation %.3f; roughness %.2f\n",
      probe.worst_face, probe.worst_edge, probe.autocorrelation_c - sample_ac[0],
      probe.autocorrelation_2c - sample_ac[1], interior, roughness);
  return kExitOk;
}

// ---- compose ----
struct ComposeArgs {
  std::string pack, size, out;
  float scale = 0.0f;
  uint64_t seed = 0;
  bool seed_given = false;
};

int run_compose(const ComposeArgs& a) {
  auto size = parse_dims(a.size, "--size");
  if (!size) return fail(size.error());
  auto cubes = read_cube_pack(a.pack);
  if (!cubes) return fail(cubes.error());
  const float scale = a.scale > 0                      ? a.scale
                      : cubes->object.render_scale > 0 ? cubes->object.render_scale
                                                       : float(cubes->set.cube_size);
  if (a.scale < 0) return fail(make_error(Errc::invalid_argument, "--scale must be positive"));
  Tiling tiling = cubes->tiling;
  bool fits = true;
  for (size_t i = 0; i < 3; ++i) fits = fits && std::ceil(double((*size)[i]) / scale) <= double(tiling.dims[i]);
  if (a.seed_given || !fits) {
    auto t = tiling_for(*size, scale, uint32_t(cubes->set.colours), a.seed_given ? a.seed : cubes->tiling.seed);
    if (!t) return fail(t.error());
    tiling = std::move(*t);
  }
  auto texture = compose(cubes->set, tiling, *size, scale);
  if (!texture) return fail(make_error(texture.error().code, file_name(a.pack) + ": " + texture.error().message));
  if (Status st = write_nifti(a.out, *texture); !st) return fail(st.error());
  std::printf("compose: %lldx%lldx%lld texture (%s, scale %.3g, %ux%ux%u cubes) -> %s\n", (long long)(*size)[0],
              (long long)(*size)[1], (long long)(*size)[2], texture->channels == 3 ? "RGB" : "scalar", double(scale),
              tiling.dims[0], tiling.dims[1], tiling.dims[2], a.out.c_str());
  return kExitOk;
}

// ---- tile ----
struct TileArgs {
  std::string dims, out;
  uint64_t seed = 1;
  int colours = 2;
};

int run_tile(const TileArgs& a) {
  auto v = parse_ints(a.dims, 3, "--dims");
  if (!v) return fail(v.error());
  for (int64_t d : *v)
    if (d <= 0 || d > 4096)
      return fail(
          make_error(Errc::invalid_argument, "--dims must lie in [1, 4096] on every axis, got '" + a.dims + "'"));
  auto tiling = make_tiling({uint32_t((*v)[0]), uint32_t((*v)[1]), uint32_t((*v)[2])}, uint32_t(a.colours), a.seed);
  if (!tiling) return fail(tiling.error());
  LabelVolume labels;
  labels.grid.dims = {(*v)[0], (*v)[1], (*v)[2]};
  labels.labels.assign(tiling->cells.begin(), tiling->cells.end());
  if (Status st = write_nifti_labels(a.out, labels); !st) return fail(st.error());
  std::printf("tile: %lldx%lldx%lld cells, %u cubes, seed %llu -> %s\n", (long long)(*v)[0], (long long)(*v)[1],
              (long long)(*v)[2], pack::cube_count(uint32_t(a.colours)), (unsigned long long)a.seed, a.out.c_str());
  return kExitOk;
}

}  // namespace

void register_cubes(CLI::App& app, ExitCode& exit_code) {
  {
    auto args = std::make_shared<CubesArgs>();
    auto* cmd = app.add_subcommand("cubes", "Synthesise a Wang cube set from a 3D sample into a cube pack");
    cmd->add_option("--sample", args->sample, "sample volume (NIfTI, NRRD, raw+JSON, VDB); scalar or RGB")->required();
    cmd->add_option("--box", args->box, "sample box x,y,z,w,h,d in voxels");
    cmd->add_option("--cube", args->cube, "cube edge C in voxels (>= 4)")->capture_default_str();
    cmd->add_option("--seed", args->seed, "random seed")->capture_default_str();
    cmd->add_option("--edges", args->edges, "edge continuity: volumes | factor | none")->capture_default_str();
    cmd->add_option("--sharpen", args->sharpen, "unsharp-mask amount, keeps each cube's mean")->capture_default_str();
    cmd->add_option("--colours", args->colours, "colours per axis k (k^4 cubes; 2..4)")->capture_default_str();
    cmd->add_option("--iterations", args->iterations, "synthesis rounds (cubes over the threshold get a new base)")
        ->capture_default_str();
    cmd->add_option("--candidates", args->candidates, "distinct random base blocks compared per cube")
        ->capture_default_str();
    cmd->add_option("--band", args->band, "deepest a face volume reaches below the face layer, voxels")
        ->capture_default_str();
    cmd->add_option("--reach-penalty", args->reach_penalty,
                    "cost per pasted voxel outside forced regions (x the sample's neighbour difference)")
        ->capture_default_str();
    cmd->add_option("--threshold", args->threshold,
                    "a cube is done once its cut error is at most this times the first round's median")
        ->capture_default_str();
    cmd->add_flag("--gradient-cost", args->gradient_cost, "divide the seam cost by the gradient magnitudes");
    cmd->add_flag("--no-fusion", args->no_fusion, "keep the cuts' seams as cut (no gradient-domain fusion)");
    cmd->add_option("--tiling", args->tiling, "cells of the stored tiling X,Y,Z")->capture_default_str();
    cmd->add_option("--scale", args->scale, "render scale stored for the object (default: the cube size)");
    cmd->add_option("--out", args->out, "output cube pack (.limner)")->required();
    cmd->add_option("--report", args->report, "JSON report: settings, timings, cut errors, seam ratios");
    cmd->callback([args, &exit_code] { exit_code = run_cubes(*args); });
  }
  {
    auto args = std::make_shared<ComposeArgs>();
    auto* cmd = app.add_subcommand("compose", "Compose a 3D texture of any size from a cube pack");
    cmd->add_option("pack", args->pack, "cube pack written by `limner-bake cubes`")->required();
    cmd->add_option("--size", args->size, "texture size X,Y,Z in voxels")->required();
    cmd->add_option("--scale", args->scale, "render scale: voxels per cube edge (default: the pack's)");
    auto* seed = cmd->add_option("--seed", args->seed, "new tiling from this seed (default: the pack's tiling)");
    cmd->add_option("--out", args->out, "output NIfTI (RGB24 or float32)")->required();
    cmd->callback([args, seed, &exit_code] {
      args->seed_given = seed->count() > 0;
      exit_code = run_compose(*args);
    });
  }
  {
    auto args = std::make_shared<TileArgs>();
    auto* cmd = app.add_subcommand("tile", "Write a Wang cube tiling as a label volume of cube indices");
    cmd->add_option("--dims", args->dims, "cells X,Y,Z")->required();
    cmd->add_option("--seed", args->seed, "random seed")->capture_default_str();
    cmd->add_option("--colours", args->colours, "colours per axis k")->capture_default_str();
    cmd->add_option("--out", args->out, "output label NIfTI")->required();
    cmd->callback([args, &exit_code] { exit_code = run_tile(*args); });
  }
}

}  // namespace limner::cli

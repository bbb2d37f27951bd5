// limner-bake transfer: recolour a volume region from a 2D example (paper section 3).
// The output covers the source region: the --box, or the bounding box of --label in --labels
// (voxels outside the label black), or the whole volume.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "cli_common.h"
#include "limner/color_transfer.h"
#include "limner/temp_file.h"
#include "limner/volume.h"

namespace limner::cli {
namespace {

struct TransferArgs {
  std::string source, labels, box, example, example_mask, out, report, plot, method = "clusters";
  int label = -1;
  bool label_given = false, example_alpha = false;
  float threshold = 0.05f, power = 8.0f;
  int max_clusters = 12;
};

std::string base_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

Result<Box> parse_box(const std::string& text, const VolumeGrid& grid, const std::string& source) {
  std::array<int64_t, 6> v{};
  std::istringstream in(text);
  for (int i = 0; i < 6; ++i) {
    std::string part;
    if (!std::getline(in, part, ',') || part.empty())
      return make_error(Errc::invalid_argument, "--box needs six integers x,y,z,w,h,d (got '" + text + "')");
    try {
      size_t used = 0;
      v[i] = std::stoll(part, &used);
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      return make_error(Errc::invalid_argument, "--box: '" + part + "' is not an integer");
    }
  }
  std::string rest;
  if (std::getline(in, rest)) return make_error(Errc::invalid_argument, "--box needs exactly six integers");
  Box box{{v[0], v[1], v[2]}, {v[3], v[4], v[5]}};
  for (int a = 0; a < 3; ++a) {
    if (box.origin[a] < 0 || box.size[a] <= 0 || box.size[a] > grid.dims[a] - box.origin[a])
      return make_error(Errc::invalid_argument, "--box " + text + " does not lie inside " + base_name(source) + " (" +
                                                    std::to_string(grid.dims[0]) + "x" + std::to_string(grid.dims[1]) +
                                                    "x" + std::to_string(grid.dims[2]) + ")");
  }
  return box;
}

int run_transfer(const TransferArgs& args) {
  if (!(args.threshold > 0.0f && args.threshold < 1.0f))
    return fail(make_error(Errc::invalid_argument, "--threshold must lie strictly between 0 and 1 (got " +
                                                       std::to_string(args.threshold) + ")"));
  if (args.label_given != !args.labels.empty())
    return fail(make_error(Errc::invalid_argument, "--labels and --label go together"));
  if (!args.labels.empty() && !args.box.empty())
    return fail(make_error(Errc::invalid_argument, "give either --labels/--label or --box, not both"));
  if (!(std::filesystem::path(args.out).has_filename()))
    return fail(make_error(Errc::invalid_argument, "--out needs a file name"));

  auto source = read_volume(args.source);
  if (!source) return fail(source.error());

  // Region: crop to the box or the label's bounding box; the mask keeps only the label.
  Volume region = std::move(*source);
  std::vector<uint8_t> mask;
  if (!args.box.empty()) {
    auto box = parse_box(args.box, region.grid, args.source);
    if (!box) return fail(box.error());
    region = crop(region, *box);
  } else if (!args.labels.empty()) {
    auto labels = read_labels(args.labels);
    if (!labels) return fail(labels.error());
    if (Status s = check_same_grid(region.grid, args.source, labels->grid, args.labels); !s.ok())
      return fail(s.error());
    Box box{{INT64_MAX, INT64_MAX, INT64_MAX}, {0, 0, 0}};
    std::array<int64_t, 3> hi{-1, -1, -1};
    const auto& g = labels->grid;
    for (int64_t z = 0; z < g.dims[2]; ++z)
      for (int64_t y = 0; y < g.dims[1]; ++y)
        for (int64_t x = 0; x < g.dims[0]; ++x)
          if (labels->labels[static_cast<size_t>(g.index(x, y, z))] == args.label) {
            const int64_t p[3] = {x, y, z};
            for (int a = 0; a < 3; ++a) box.origin[a] = std::min(box.origin[a], p[a]), hi[a] = std::max(hi[a], p[a]);
          }
    if (hi[0] < 0)
      return fail(make_error(Errc::not_found,
                             base_name(args.labels) + ": label " + std::to_string(args.label) + " does not occur"));
    for (int a = 0; a < 3; ++a) box.size[a] = hi[a] - box.origin[a] + 1;
    region = crop(region, box);
    mask.resize(static_cast<size_t>(box.voxel_count()));
    for (int64_t z = 0; z < box.size[2]; ++z)
      for (int64_t y = 0; y < box.size[1]; ++y)
        for (int64_t x = 0; x < box.size[0]; ++x)
          mask[static_cast<size_t>(x + box.size[0] * (y + box.size[1] * z))] =
              labels->labels[static_cast<size_t>(g.index(box.origin[0] + x, box.origin[1] + y, box.origin[2] + z))] ==
              args.label;
  }

  auto example = read_image(args.example, args.example_alpha);
  if (!example) return fail(example.error());
  if (!args.example_mask.empty()) {
    auto m = read_mask_image(args.example_mask, example->width, example->height);
    if (!m) return fail(m.error());
    if (example->mask.empty())
      example->mask = std::move(*m);
    else
      for (size_t i = 0; i < example->mask.size(); ++i) example->mask[i] = example->mask[i] && (*m)[i];
  }

  TransferOptions options;
  options.threshold = args.threshold;
  options.method = args.method == "reinhard" ? TransferOptions::Method::reinhard : TransferOptions::Method::clusters;
  options.weight_power = args.power;
  options.max_clusters = args.max_clusters;
  options.progress = true;
  TransferReport report;
  auto result = transfer_colors(region, mask, *example, options, &report);
  if (!result) {
    Error e = std::move(result).error();
    // Name the file the problem is in.
    if (e.message.rfind("source", 0) == 0)
      e.message = base_name(args.source) + ": " + e.message;
    else if (e.message.rfind("example", 0) == 0)
      e.message = base_name(args.example) + ": " + e.message;
    return fail(e);
  }
  // Report and plot are staged first and committed after the volume: a failure leaves none of them.
  std::vector<TempFile> staged;
  auto stage = [&](const std::string& path, const std::string& text) -> Status {
    if (path.empty()) return {};
    auto file = stage_file(path, text);
    if (!file.ok()) return file.error();
    staged.push_back(std::move(*file));
    return {};
  };
  if (Status s = stage(args.report, transfer_report_json(report)); !s.ok()) return fail(s.error());
  if (Status s = stage(args.plot, transfer_plot_svg(report)); !s.ok()) return fail(s.error());
  if (Status s = write_nifti(args.out, *result); !s.ok()) return fail(s.error());
  for (TempFile& f : staged)
    if (Status s = f.commit(); !s.ok()) {
      std::error_code ec;
      std::filesystem::remove(args.out, ec);  // the volume is not whole without what was asked with it
      return fail(s.error());
    }
  std::printf(
      "transfer: %s, %zu example / %zu source clusters (fit errors %.3f / %.3f), mapping error %.4f; "
      "%lld voxels, fit %.2f s, transfer %.3f s -> %s\n",
      args.method.c_str(), report.example.clusters.size(), report.source.clusters.size(), report.example.fit_error,
      report.source.fit_error, report.mapping.error, static_cast<long long>(report.region_voxels), report.fit_seconds,
      report.transfer_seconds, args.out.c_str());
  return kExitOk;
}

}  // namespace

void register_transfer(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<TransferArgs>();
  auto* cmd =
      app.add_subcommand("transfer", "Recolour a volume region from a 2D example illustration (l-alpha-beta clusters)");
  cmd->add_option("--source", args->source, "Source volume (.nii, .nii.gz, .nrrd, .nhdr, .raw + .json, .vdb)")
      ->required();
  cmd->add_option("--labels", args->labels, "Label volume on the source grid");
  cmd->add_option("--label", args->label, "Label value selecting the source region")->each([args](const std::string&) {
    args->label_given = true;
  });
  cmd->add_option("--box", args->box, "Source region as x,y,z,w,h,d voxels");
  cmd->add_option("--example", args->example, "Example image (PNG, JPEG, TIFF, EXR, ...)")->required();
  cmd->add_option("--example-mask", args->example_mask, "Mask image: bright pixels are the example region");
  cmd->add_flag("--example-alpha", args->example_alpha, "Use the example's alpha channel as its mask");
  cmd->add_option("--out", args->out, "Output RGB24 NIfTI (.nii or .nii.gz)")->required();
  cmd->add_option("--threshold", args->threshold, "Cluster fit error threshold in (0,1)")->capture_default_str();
  cmd->add_option("--method", args->method, "clusters (the paper) or reinhard (global baseline)")
      ->check(CLI::IsMember({"clusters", "reinhard"}))
      ->capture_default_str();
  cmd->add_option("--power", args->power, "Exponent p of the blend weight q(D) = 1/D^p")->capture_default_str();
  cmd->add_option("--max-clusters", args->max_clusters, "Most clusters per fit (1..32)")
      ->check(CLI::Range(1, 32))
      ->capture_default_str();
  cmd->add_option("--report", args->report, "Write a JSON report (clusters, mapping, errors, time)");
  cmd->add_option("--plot", args->plot, "Write an SVG of the channel histograms with the fitted Gaussians");
  cmd->callback([args, &exit_code] { exit_code = run_transfer(*args); });
}

}  // namespace limner::cli

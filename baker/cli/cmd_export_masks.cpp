// limner-bake export-masks PACK DIR: every object's mask as its own .vdb file, for tools that read
// OpenVDB (pyopenvdb, Blender, Houdini) without Limner's reader: the MASK section's grids, each
// written alone, to DIR/<grid name>.vdb (a temporary file renamed into place).
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string_view>

#include "cli_common.h"
#include "limner/mask_codec.h"
#include "limner/pack.h"
#include "limner/temp_file.h"

namespace limner::cli {
namespace {

namespace fs = std::filesystem;

struct ExportMasksArgs {
  std::string pack, dir;
};

// A file name from a grid name: letters, digits, '-', '_' and '.' kept, anything else '_', and
// "_2", "_3"... for names already written.
std::string file_stem(const std::string& grid_name, std::map<std::string, int>& taken) {
  std::string stem;
  for (char c : grid_name) {
    const bool keep = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '-' ||
                      c == '_' || (c == '.' && !stem.empty());
    stem += keep ? c : '_';
  }
  if (stem.empty()) stem = "object";
  const int n = ++taken[stem];
  return n == 1 ? stem : stem + "_" + std::to_string(n);
}

int run_export_masks(const ExportMasksArgs& a) {
  auto pack = PackReader::open(a.pack);
  if (!pack) return fail(pack.error());
  const pack::SectionEntry* mask = pack->find(pack::kKindMask);
  if (!mask) return fail(Error{Errc::not_found, a.pack + ": has no MASK section (an unsegmented pack has no masks)"});
  auto bytes = pack->read(*mask);
  if (!bytes) return fail(Error{bytes.error().code, a.pack + ": " + bytes.error().message});
  auto grids = split_mask_grids(bytes->bytes());
  if (!grids) return fail(Error{grids.error().code, a.pack + ": " + grids.error().message});
  std::error_code ec;
  fs::create_directories(a.dir, ec);
  if (ec) return fail(Error{Errc::io_error, a.dir + ": cannot create the directory (" + ec.message() + ")"});
  std::map<std::string, int> taken;
  for (const auto& g : *grids) {
    const std::string path = (fs::path(a.dir) / (file_stem(g.grid_name, taken) + ".vdb")).string();
    const std::string_view view(reinterpret_cast<const char*>(g.vdb.data()), g.vdb.size());
    if (auto st = write_file_atomically(path, view); !st) return fail(st.error());
    std::printf("%s: grid \"%s\", %zu bytes\n", path.c_str(), g.grid_name.c_str(), g.vdb.size());
  }
  std::printf("export-masks: %zu grids from %s\n", grids->size(), a.pack.c_str());
  return kExitOk;
}

}  // namespace

void register_export_masks(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<ExportMasksArgs>();
  auto* cmd = app.add_subcommand("export-masks", "Write every object's mask of a pack as its own OpenVDB file");
  cmd->add_option("pack", args->pack, "Pack (.limner)")->required();
  cmd->add_option("dir", args->dir, "Output directory (created); files are named after the objects")->required();
  cmd->callback([args, &exit_code] { exit_code = run_export_masks(*args); });
}

}  // namespace limner::cli

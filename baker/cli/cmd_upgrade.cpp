// limner-bake upgrade OLD.limner NEW.limner [--force]: a pack of format 1.0 / 1.1 becomes 1.2
// (GPU-ready sections, per-object MASK, SVOL as the bake stores it now, GRAD left to the player)
// without re-synthesis; other sections stay byte-identical. A 1.2 pack with an older SVOL or a
// GRAD section gets SVOL rewritten and GRAD dropped.
#include <cstdio>
#include <memory>

#include "cli_common.h"
#include "limner/pipeline.h"

namespace limner::cli {
namespace {

struct UpgradeArgs {
  std::string in, out;
  bool force = false;
};

int run_upgrade(const UpgradeArgs& a) {
  UpgradeOptions options;
  options.force = a.force;
  auto report = upgrade_pack(a.in, a.out, options);
  if (!report) return fail(report.error());
  auto listed = [](const std::vector<std::string>& kinds, const char* what) {
    std::string text;
    for (const auto& k : kinds) text += (text.empty() ? "" : ", ") + k;
    return text.empty() ? text : text + " " + what + ", ";
  };
  std::printf("%s: format 1.2 (%s%severy other section copied), %.1f -> %.1f MiB\n", a.out.c_str(),
              listed(report->written, "written").c_str(), listed(report->dropped, "dropped").c_str(),
              double(report->old_bytes) / (1024.0 * 1024.0), double(report->new_bytes) / (1024.0 * 1024.0));
  return kExitOk;
}

}  // namespace

void register_upgrade(CLI::App& app, ExitCode& exit_code) {
  auto args = std::make_shared<UpgradeArgs>();
  auto* cmd =
      app.add_subcommand("upgrade", "Upgrade a pack of format 1.0 or 1.1 to 1.2, or an older SVOL, without re-baking");
  cmd->add_option("old", args->in, "Pack to upgrade (.limner)")->required();
  cmd->add_option("new", args->out, "Upgraded pack; refused if it exists, unless --force")->required();
  cmd->add_flag("--force,-f", args->force, "Replace the output pack");
  cmd->callback([args, &exit_code] { exit_code = run_upgrade(*args); });
}

}  // namespace limner::cli

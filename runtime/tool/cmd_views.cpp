// limner-play views PACK list|add|remove|rename: the pack's named views (VIEW section). Every
// change is a safe save (view_state.h): a new pack beside the old one, validated, renamed over it.
#include <cstdio>
#include <memory>
#include <string>

#include "limner/exit_codes.h"
#include "limner/pack.h"
#include "limner/view_section.h"
#include "play_common.h"

namespace limner::play {
namespace {

struct ViewsArgs {
  std::string pack;
  bool json = false;
  std::string name, new_name;
  SceneOptions scene;
};

int fail(const std::string& what, Errc code) {
  std::fprintf(stderr, "limner-play: views: %s\n", what.c_str());
  return exit_code(code);
}
int fail(const Error& e) { return fail(e.message, e.code); }

int fail_status(limner_status st) { return fail(limner_last_error(), Errc(int(st))); }

// The pack, opened (its fingerprint first: a change from here on is refused at save), and its
// views checked readable.
struct OpenPack {
  limner_pack* pack = nullptr;
  ~OpenPack() { limner_pack_close(pack); }
};
limner_status open_pack(const ViewsArgs& a, OpenPack& p) {
  if (limner_status st = limner_pack_open(a.pack.c_str(), &p.pack); st != LIMNER_OK) return st;
  uint32_t n = 0;
  return limner_pack_view_count(p.pack, &n);
}

// Read-only: the schema's own reader, which also gives each view's mode.
int list(const ViewsArgs& a) {
  auto reader = PackReader::open(a.pack);
  if (!reader) return fail(reader.error());
  auto set = views::read_views(*reader);
  if (!set) return fail(set.error());
  if (a.json) {
    std::printf("%s\n", views::to_json(*set).c_str());
    return 0;
  }
  for (const auto& v : set->views) std::printf("%s\t%s\n", v.name.c_str(), v.slice ? "slice" : "volume");
  return 0;
}

// The view the options describe, from a renderer on a 1x1 headless context, saved into the pack.
int add(const ViewsArgs& a) {
  OpenPack p;
  if (limner_status st = open_pack(a, p); st != LIMNER_OK) return fail_status(st);
  limner_headless* headless = nullptr;
  limner_renderer* r = nullptr;
  int code = 0;
  if (limner_status st = limner_headless_create(1, 1, &headless); st != LIMNER_OK) {
    code = fail(std::string("no headless OpenGL context: ") + limner_last_error(), Errc(int(st)));
  } else if (limner_status st2 = limner_renderer_create(p.pack, nullptr, &r); st2 != LIMNER_OK) {
    code = fail_status(st2);
  } else {
    float yaw, pitch, distance;
    if (!apply_scene_options(a.scene, p.pack, r, yaw, pitch, distance))
      code = kExitUsage;
    else if (limner_status st3 = limner_save_view(p.pack, r, a.name.c_str()); st3 != LIMNER_OK)
      code = fail_status(st3);
  }
  limner_renderer_destroy(r);
  limner_headless_destroy(headless);
  if (code != 0) return code;
  uint32_t n = 0;
  limner_pack_view_count(p.pack, &n);
  std::printf("added view '%s' to %s (%u views)\n", a.name.c_str(), a.pack.c_str(), n);
  return 0;
}

int remove(const ViewsArgs& a) {
  OpenPack p;
  if (limner_status st = open_pack(a, p); st != LIMNER_OK) return fail_status(st);
  if (limner_status st = limner_remove_view(p.pack, a.name.c_str()); st != LIMNER_OK) return fail_status(st);
  std::printf("removed view '%s' from %s\n", a.name.c_str(), a.pack.c_str());
  return 0;
}

int rename(const ViewsArgs& a) {
  OpenPack p;
  if (limner_status st = open_pack(a, p); st != LIMNER_OK) return fail_status(st);
  if (limner_status st = limner_rename_view(p.pack, a.name.c_str(), a.new_name.c_str()); st != LIMNER_OK)
    return fail_status(st);
  std::printf("renamed view '%s' to '%s' in %s\n", a.name.c_str(), a.new_name.c_str(), a.pack.c_str());
  return 0;
}

}  // namespace

void register_views(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<ViewsArgs>();
  auto* cmd =
      app.add_subcommand("views", "list, add, remove and rename the pack's named views (saved into the pack safely)");
  cmd->add_option("pack", args->pack, "illustration pack (.limner)")->required();
  cmd->require_subcommand(1);
  auto* l = cmd->add_subcommand("list", "the views: NAME<TAB>MODE per line, or the VIEW JSON");
  l->add_flag("--json", args->json, "print the VIEW section's JSON (SPEC.md \"VIEW\")");
  l->callback([args, &exit_code] { exit_code = list(*args); });
  auto* a = cmd->add_subcommand("add", "add a view made of render options (those of `render`, without --size/--out)");
  a->add_option("name", args->name, "1..63 bytes of UTF-8, not yet a view of the pack");  // "" is refused by add
  add_scene_options(*a, args->scene);
  a->callback([args, &exit_code] { exit_code = add(*args); });
  auto* r = cmd->add_subcommand("remove", "remove a view");
  r->add_option("name", args->name, "the view's name")->required();
  r->callback([args, &exit_code] { exit_code = remove(*args); });
  auto* n = cmd->add_subcommand("rename", "rename a view");
  n->add_option("old", args->name, "the view's name")->required();
  n->add_option("new", args->new_name, "its new name");  // "" is refused by rename
  n->callback([args, &exit_code] { exit_code = rename(*args); });
}

}  // namespace limner::play

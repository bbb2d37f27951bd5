// limner-play views PACK list|add|remove|rename: the pack's named views (VIEW section). Every
// change is a safe save (view_state.h): a new pack beside the old one, validated, renamed over it.
#include <cstdio>
#include <memory>
#include <string>

#include "limner/exit_codes.h"
#include "play_common.h"
#include "view_state.h"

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

int list(const ViewsArgs& a) {
  auto pack = open_savable(a.pack);
  if (!pack) return fail(pack.error());
  if (a.json) {
    std::printf("%s\n", views::to_json(pack->views).c_str());
    return 0;
  }
  for (const auto& v : pack->views.views) std::printf("%s\t%s\n", v.name.c_str(), v.slice ? "slice" : "volume");
  return 0;
}

// The view the options describe, from a renderer on a 1x1 headless context.
Result<views::NamedView> view_from_options(const ViewsArgs& a) {
  limner_pack* pack = nullptr;
  if (limner_status st = limner_pack_open(a.pack.c_str(), &pack); st != LIMNER_OK)
    return make_error(Errc(int(st)), limner_last_error());
  limner_headless* headless = nullptr;
  limner_renderer* r = nullptr;
  Result<views::NamedView> out = make_error(Errc::invalid_argument, "bad render options");
  if (limner_status st = limner_headless_create(1, 1, &headless); st != LIMNER_OK) {
    out = make_error(Errc(int(st)), std::string("no headless OpenGL context: ") + limner_last_error());
  } else if (limner_status st2 = limner_renderer_create(pack, nullptr, &r); st2 != LIMNER_OK) {
    out = make_error(Errc(int(st2)), limner_last_error());
  } else {
    const auto defaults = object_defaults(r);
    float yaw, pitch, distance;
    if (apply_scene_options(a.scene, a.pack, pack, r, yaw, pitch, distance))
      out = capture_view(pack, r, defaults, a.name);
  }
  limner_renderer_destroy(r);
  limner_headless_destroy(headless);
  limner_pack_close(pack);
  return out;
}

int add(const ViewsArgs& a) {
  auto pack = open_savable(a.pack);  // the fingerprint comes first: a change from here on is refused
  if (!pack) return fail(pack.error());
  if (std::string why = views::check_new_name(pack->views, a.name); !why.empty())
    return fail(why, Errc::invalid_argument);
  auto view = view_from_options(a);
  if (!view) return fail(view.error());
  views::ViewSet set = pack->views;
  set.views.push_back(std::move(*view));
  if (Status s = save_views(*pack, set); !s) return fail(s.error());
  std::printf("added view '%s' to %s (%zu views)\n", a.name.c_str(), a.pack.c_str(), set.views.size());
  return 0;
}

int remove(const ViewsArgs& a) {
  auto pack = open_savable(a.pack);
  if (!pack) return fail(pack.error());
  views::ViewSet set = pack->views;
  const auto before = set.views.size();
  std::erase_if(set.views, [&](const views::NamedView& v) { return v.name == a.name; });
  if (set.views.size() == before) return fail(a.pack + ": no view named '" + a.name + "'", Errc::not_found);
  if (Status s = save_views(*pack, set); !s) return fail(s.error());
  std::printf("removed view '%s' from %s\n", a.name.c_str(), a.pack.c_str());
  return 0;
}

int rename(const ViewsArgs& a) {
  auto pack = open_savable(a.pack);
  if (!pack) return fail(pack.error());
  views::ViewSet set = pack->views;
  views::NamedView* v = set.find(a.name);
  if (!v) return fail(a.pack + ": no view named '" + a.name + "'", Errc::not_found);
  if (std::string why = views::check_new_name(set, a.new_name); !why.empty()) return fail(why, Errc::invalid_argument);
  v->name = a.new_name;
  if (Status s = save_views(*pack, set); !s) return fail(s.error());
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

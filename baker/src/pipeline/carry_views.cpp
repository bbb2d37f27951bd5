// The new pack's VIEW section: the previous pack's views plus the recipe's (pipeline_internal.h).
#include <cstdio>
#include <set>

#include "limner/pack.h"
#include "pipeline_internal.h"

namespace limner::detail {
namespace {

// Drops the overrides of objects the recipe no longer has; true if any was dropped.
bool drop_missing_objects(views::NamedView& v, const std::set<std::string>& objects,
                          std::vector<std::string>& warnings) {
  const size_t before = v.objects.size();
  std::erase_if(v.objects, [&](const views::ObjectOverride& o) {
    if (objects.count(o.name)) return false;
    warnings.push_back("view '" + v.name + "' names object '" + o.name +
                       "', which this bake no longer has; the view keeps working without it");
    return true;
  });
  return v.objects.size() != before;
}

}  // namespace

Result<CarriedViews> carry_views(const Recipe& recipe, const std::string& previous_pack) {
  CarriedViews out;
  views::ViewSet set;
  std::optional<PackReader> prev;
  const pack::SectionEntry* prev_entry = nullptr;
  if (!previous_pack.empty()) {
    // A previous pack that cannot be read has no views to carry (plan_objects says why).
    if (auto r = PackReader::open(previous_pack); r.ok()) {
      prev.emplace(std::move(*r));
      prev_entry = prev->find(pack::kKindViews);
      if (prev_entry) {
        auto old = views::read_views(*prev);
        if (!old.ok())
          return make_error(old.error().code,
                            previous_pack + ": its views cannot be carried into the new pack: " + old.error().message);
        set = std::move(*old);
      }
    }
  }
  std::set<std::string> objects;
  for (const ObjectSpec& o : recipe.objects) objects.insert(o.name);
  bool changed = !recipe.views.empty();
  for (views::NamedView& v : set.views) changed |= drop_missing_objects(v, objects, out.warnings);
  for (const views::NamedView& rv : recipe.views) {
    views::NamedView v = rv;
    drop_missing_objects(v, objects, out.warnings);
    if (views::NamedView* old = set.find(v.name))
      *old = std::move(v);
    else
      set.views.push_back(std::move(v));
  }
  if (prev_entry && !changed) {  // the previous section, byte for byte
    auto stored = prev->stored_view(*prev_entry);
    if (!stored.ok()) return std::move(stored).error();
    out.stored_entry = *prev_entry;
    out.stored_bytes.assign(stored->begin(), stored->end());
    return out;
  }
  if (!set.views.empty()) out.json = views::to_json(set);
  return out;
}

}  // namespace limner::detail

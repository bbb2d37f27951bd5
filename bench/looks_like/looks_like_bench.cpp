// looks_like_bench: how much each object's rendered texture looks like its example image (the
// definition: docs/cubes.md, "Looks like its example"). For every object of the pack with an
// example image in the recipe, renders four slices through its centre at 8 px per voxel and
// compares their 5x5 CIELab patches with the example's by bidirectional nearest-patch distance
// at three octaves, the example's scale free (1/4 .. 2); prints the figure, the best scale, the
// three octaves' figures and the palette fit. The independent implementation of the same measure
// is ../shared/tools/looks_like; --png-dir writes the renders it takes (cross_check.sh runs it).
//
//   looks_like_bench RECIPE.json PACK.limner [--object NAME]... [--json] [--png-dir DIR]
//                    [--region ids|diff] [--seed N]
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "limner/exit_codes.h"
#include "limner/recipe.h"
#include "limner/volume.h"
#include "looks_like.h"

namespace {

namespace fs = std::filesystem;
using namespace looks_like;

constexpr const char* kUsage =
    "usage: looks_like_bench RECIPE.json PACK.limner [--object NAME]... [--json] [--png-dir DIR] [--region ids|diff] "
    "[--seed N]\n"
    "  --object NAME   only this object (repeatable); default: every object of the pack with an example\n"
    "  --json          print JSON instead of a table\n"
    "  --png-dir DIR   write OBJECT_PLANE.png (shown), OBJECT_PLANE_off.png (hidden), OBJECT_PLANE_region.png\n"
    "                  (the pixels measured; the rest dimmed), OBJECT_example.png (the crop) and\n"
    "                  cross_check.sh, which runs ../shared/tools/looks_like on the same renders\n"
    "  --region R      the object's pixels: ids (default: the object-id render) or diff (shown vs hidden,\n"
    "                  closed, filled and opened exactly as the Python does)\n"
    "  --seed N        seed of the random patch and pixel draws (default 0); other seeds show the sampling noise\n";

// One line: a message of several lines (a recipe's problems) joined by "; ".
int fail(int code, const std::string& message) {
  std::string line;
  size_t start = 0;
  while (start <= message.size()) {
    size_t end = message.find('\n', start);
    if (end == std::string::npos) end = message.size();
    std::string part = message.substr(start, end - start);
    part.erase(0, part.find_first_not_of(" \t"));
    if (!part.empty()) line += (line.empty() ? "" : line.back() == ':' ? " " : "; ") + part;
    start = end + 1;
  }
  std::fprintf(stderr, "looks_like_bench: %s\n", line.c_str());
  return code;
}

std::string named(const std::string& path, const std::string& message) {
  return message.find(path) != std::string::npos ? message : path + ": " + message;
}

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

struct Row {
  std::string name;
  limner::ExampleSpec example;
  int example_w = 0, example_h = 0;
  Figure figure;
  PaletteFit palette;
  size_t object_pixels = 0;
  std::vector<std::string> planes;
  double seconds = 0;
};

Region region_of(const PlaneRender& p, uint32_t index, bool diff) {
  Region r;
  r.w = p.w, r.h = p.h;
  r.rgb.resize(size_t(p.w) * size_t(p.h) * 3);
  for (size_t i = 0; i < size_t(p.w) * size_t(p.h); ++i)
    for (size_t c = 0; c < 3; ++c) r.rgb[i * 3 + c] = float(p.on[i * 4 + c] / 255.0);
  if (diff) {
    r.mask = diff_region(p.on, p.off, p.w, p.h);
  } else {  // the id render: red = OBJS index + 1
    r.mask.resize(size_t(p.w) * size_t(p.h));
    for (size_t i = 0; i < r.mask.size(); ++i) r.mask[i] = p.ids[i * 4] == index + 1 ? 1 : 0;
  }
  return r;
}

std::string write_rgb_png(const fs::path& path, int w, int h, const std::vector<uint8_t>& rgb) {
  std::vector<uint8_t> rgba(size_t(w) * size_t(h) * 4, 255);
  for (size_t i = 0; i < size_t(w) * size_t(h); ++i)
    for (size_t c = 0; c < 3; ++c) rgba[i * 4 + c] = rgb[i * 3 + c];
  if (limner_write_png(path.c_str(), w, h, rgba.data()) != LIMNER_OK) return named(path, limner_last_error());
  return "";
}

std::string fixed(double v, int digits) {
  char b[32];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

nlohmann::ordered_json row_json(const Row& r, const std::string& region) {
  nlohmann::ordered_json o;
  o["object"] = r.name;
  auto round3 = [](double v) { return std::round(v * 1000) / 1000; };
  if (r.figure.measured) {
    o["looks_like"] = round3(r.figure.looks_like);
    o["scale"] = r.figure.scale;
    o["per_octave"] = {round3(r.figure.per_octave[0]), round3(r.figure.per_octave[1]), round3(r.figure.per_octave[2])};
    o["d"] = {round3(r.figure.d[0]), round3(r.figure.d[1]), round3(r.figure.d[2])};
  } else {
    o["looks_like"] = nullptr;
    o["why"] = "example or object region too small";
  }
  o["palette_fit"] = round3(r.palette.fit);
  o["delta_e"] = kPaletteDeltaE;
  o["palette_pixels"] = r.palette.pixels;
  nlohmann::ordered_json ex{{"image", r.example.image}, {"width", r.example_w}, {"height", r.example_h}};
  if (r.example.crop) ex["crop"] = *r.example.crop;
  o["example"] = ex;
  o["object_pixels"] = r.object_pixels;
  o["planes"] = r.planes;
  o["region"] = region;
  o["seconds"] = std::round(r.seconds * 100) / 100;
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> positional, only;
  bool json = false, diff = false;
  uint64_t seed = 0;
  std::string png_dir;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](std::string& out) {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    std::string v;
    if (a == "--help" || a == "-h") {
      std::fputs(kUsage, stdout);
      return 0;
    } else if (a == "--json") {
      json = true;
    } else if (a == "--object") {
      if (!value(v)) return fail(limner::kExitUsage, "--object needs a name");
      only.push_back(v);
    } else if (a == "--png-dir") {
      if (!value(png_dir)) return fail(limner::kExitUsage, "--png-dir needs a folder");
    } else if (a == "--region") {
      if (!value(v) || (v != "ids" && v != "diff")) return fail(limner::kExitUsage, "--region takes ids or diff");
      diff = v == "diff";
    } else if (a == "--seed") {
      char* end = nullptr;
      if (!value(v) || v.empty() || (seed = std::strtoull(v.c_str(), &end, 10), *end != '\0'))
        return fail(limner::kExitUsage, "--seed takes a whole number");
    } else if (a.size() > 1 && a[0] == '-') {
      return fail(limner::kExitUsage, "unknown option " + a + " (--help lists them)");
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2) return fail(limner::kExitUsage, "needs RECIPE.json and PACK.limner (--help)");
  const std::string recipe_path = positional[0], pack_path = positional[1];

  auto recipe = limner::load_recipe(recipe_path);
  if (!recipe) return fail(limner::exit_code(recipe.error().code), named(recipe_path, recipe.error().message));
  Renders renders;
  // limner_status values equal limner::Errc's
  if (std::string e = renders.open(pack_path); !e.empty())
    return fail(limner::exit_code(limner::Errc(renders.status())), e);

  // The objects: of the pack, with an example in the recipe (or those named, which must be).
  std::vector<std::pair<const limner::ObjectSpec*, uint32_t>> objects;
  auto spec_of = [&](const std::string& name) -> const limner::ObjectSpec* {
    for (const auto& o : recipe->objects)
      if (o.name == name) return &o;
    return nullptr;
  };
  if (!only.empty()) {
    for (const auto& name : only) {
      const int32_t index = limner_pack_find_object(renders.pack(), name.c_str());
      if (index < 0) return fail(limner::kExitFailure, pack_path + ": no object named " + name);
      const limner::ObjectSpec* spec = spec_of(name);
      if (!spec) return fail(limner::kExitFailure, recipe_path + ": no object named " + name);
      if (!spec->example) return fail(limner::kExitFailure, recipe_path + ": object " + name + " has no example image");
      objects.emplace_back(spec, uint32_t(index));
    }
  } else {
    for (uint32_t i = 0; i < limner_pack_object_count(renders.pack()); ++i) {
      limner_object_info info{};
      limner_pack_object_info(renders.pack(), i, &info);
      if (const limner::ObjectSpec* spec = spec_of(info.name); spec && spec->example) objects.emplace_back(spec, i);
    }
    if (objects.empty())
      return fail(limner::kExitFailure, pack_path + ": no object has an example image in " + recipe_path);
  }
  if (!png_dir.empty()) {
    std::error_code ec;
    fs::create_directories(png_dir, ec);
    if (ec) return fail(limner::kExitUnreadable, png_dir + ": cannot create the folder: " + ec.message());
  }

  std::vector<Row> rows;
  std::string script =
      "#!/bin/sh\n# ../shared/tools/looks_like on exactly the renders looks_like_bench measured\n"
      "T=${LOOKS_LIKE:-../shared/tools/looks_like}\n";
  for (const auto& [spec, index] : objects) {
    const auto start = std::chrono::steady_clock::now();
    Row row;
    row.name = spec->name;
    row.example = *spec->example;
    // The example: RGB in [0,1] back to its 8-bit values (as PIL holds them), cropped.
    auto image = limner::read_image(row.example.image);
    if (!image) return fail(limner::exit_code(image.error().code), named(row.example.image, image.error().message));
    int x0 = 0, y0 = 0, w = image->width, h = image->height;
    if (const auto& c = row.example.crop) {
      x0 = (*c)[0], y0 = (*c)[1], w = (*c)[2], h = (*c)[3];
      if (x0 < 0 || y0 < 0 || w <= 0 || h <= 0 || x0 + w > image->width || y0 + h > image->height)
        return fail(limner::kExitFailure,
                    recipe_path + ": object " + row.name + ": crop lies outside " + row.example.image);
    }
    Image8 example{w, h, std::vector<uint8_t>(size_t(w) * size_t(h) * 3)};
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int c = 0; c < 3; ++c)
          example.rgb[(size_t(y) * size_t(w) + size_t(x)) * 3 + size_t(c)] = uint8_t(std::lround(
              image->rgb[(size_t(y + y0) * size_t(image->width) + size_t(x + x0)) * 3 + size_t(c)] * 255.0));
    row.example_w = w, row.example_h = h;

    ObjectRenders planes;
    if (std::string e = renders.render(index, diff || !png_dir.empty(), planes); !e.empty())
      return fail(limner::exit_code(limner::Errc(renders.status())), e);
    std::vector<Region> regions;
    for (const PlaneRender& p : planes.planes) {
      regions.push_back(region_of(p, index, diff));
      for (uint8_t m : regions.back().mask) row.object_pixels += m;
      row.planes.push_back(p.name);
    }
    row.figure = measure(example, regions, seed);
    row.palette = palette_fit(example, regions, seed);

    if (!png_dir.empty()) {
      std::string example_arg = row.example.image;  // IMAGE[@x,y,w,h] as the Python takes it
      if (row.example.crop)
        example_arg +=
            "@" + std::to_string(x0) + "," + std::to_string(y0) + "," + std::to_string(w) + "," + std::to_string(h);
      std::string line = "echo " + shell_quoted(row.name) + "; \"$T\" " + shell_quoted(example_arg);
      for (size_t i = 0; i < planes.planes.size(); ++i) {
        const PlaneRender& p = planes.planes[i];
        const fs::path on = fs::absolute(fs::path(png_dir) / (row.name + "_" + p.name + ".png"));
        const fs::path off = fs::absolute(fs::path(png_dir) / (row.name + "_" + p.name + "_off.png"));
        const fs::path measured = fs::absolute(fs::path(png_dir) / (row.name + "_" + p.name + "_region.png"));
        std::vector<uint8_t> shown = p.on;  // the region measured; the rest dimmed to a quarter
        for (size_t k = 0; k < regions[i].mask.size(); ++k)
          if (!regions[i].mask[k])
            for (size_t c = 0; c < 3; ++c) shown[k * 4 + c] = uint8_t(shown[k * 4 + c] / 4);
        if (limner_write_png(on.c_str(), p.w, p.h, p.on.data()) != LIMNER_OK ||
            limner_write_png(off.c_str(), p.w, p.h, p.off.data()) != LIMNER_OK ||
            limner_write_png(measured.c_str(), p.w, p.h, shown.data()) != LIMNER_OK)
          return fail(limner::kExitUnreadable, named(png_dir, limner_last_error()));
        line += " " + shell_quoted(on.string()) + " " + shell_quoted(off.string());
      }
      if (std::string e = write_rgb_png(fs::path(png_dir) / (row.name + "_example.png"), w, h, example.rgb); !e.empty())
        return fail(limner::kExitUnreadable, e);
      script += line + "\n";
    }
    row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    rows.push_back(std::move(row));
  }
  if (!png_dir.empty()) {
    const fs::path p = fs::path(png_dir) / "cross_check.sh";
    std::ofstream f(p);
    f << script;
    if (!f) return fail(limner::kExitUnreadable, p.string() + ": cannot write");
    f.close();
    fs::permissions(p, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec, fs::perm_options::add);
  }

  const std::string region = diff ? "diff" : "ids";
  if (json) {
    nlohmann::ordered_json out{{"recipe", recipe_path},
                               {"pack", pack_path},
                               {"device", renders.device()},
                               {"pixels_per_voxel", kPixelsPerVoxel},
                               {"seed", seed},
                               {"objects", nlohmann::ordered_json::array()}};
    for (const Row& r : rows) out["objects"].push_back(row_json(r, region));
    std::printf("%s\n", out.dump(1).c_str());
    return 0;
  }
  std::printf(
      "looks_like_bench: %s on %s (%s); 4 planes through each object's centre at %d px per voxel, "
      "object pixels from the %s\n",
      recipe_path.c_str(), pack_path.c_str(), renders.device(), kPixelsPerVoxel,
      diff ? "shown/hidden difference" : "object-id render");
  std::printf(
      "| object | looks like | best example scale | octave 1 | octave 1/2 | octave 1/4 | palette fit | example px | "
      "object px | planes |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  bool unmeasured = false;
  for (const Row& r : rows) {
    const Figure& f = r.figure;
    unmeasured = unmeasured || !f.measured;
    std::printf("| %s | %s | %s | %s | %s | %s | %.3f | %dx%d | %zu | %zu |\n", r.name.c_str(),
                f.measured ? fixed(f.looks_like, 3).c_str() : "n/a",
                f.measured ? fixed(f.scale, f.scale < 1 ? 2 : 0).c_str() : "",
                f.measured ? fixed(f.per_octave[0], 3).c_str() : "",
                f.measured ? fixed(f.per_octave[1], 3).c_str() : "",
                f.measured ? fixed(f.per_octave[2], 3).c_str() : "", r.palette.fit, r.example_w, r.example_h,
                r.object_pixels, r.planes.size());
  }
  if (unmeasured)
    std::printf(
        "n/a: at no example scale did all three octaves have %d object patches and an example of at least %d px "
        "a side (an example needs >= %d px a side: scale 2, octave 1/4)\n",
        kMinObjectPatches, 6 * kPatch, 6 * kPatch * 2);
  return 0;
}

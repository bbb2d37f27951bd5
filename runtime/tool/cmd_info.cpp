// limner-play info / validate: what a pack holds, and whether it is sound.
//
// Exit codes: the table of limner/exit_codes.h (README.md): 0 sound, 3 unreadable file,
// 4 malformed pack, 5 newer format version or unsupported required feature, 6 out of memory.
#include <cinttypes>
#include <cstdio>
#include <cstring>
#include <string>

#include "info_describe.h"
#include "limner/exit_codes.h"
#include "limner/pack.h"
#include "limner/pack_views.h"
#include "limner/view_section.h"
#include "play_common.h"

namespace limner::play {

namespace {

int exit_code_for(Errc e) { return exit_code(e); }

// Numbers as the text output shows them: floats to 4 digits, arrays in parentheses.
std::string num(const json& j) {
  if (j.is_number_float()) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.4g", j.get<double>());
    return buf;
  }
  if (j.is_array()) {
    std::string s = "(";
    for (size_t i = 0; i < j.size(); ++i) {
      if (i) s.append(", ");
      s.append(num(j[i]));
    }
    return s + ")";
  }
  return j.dump();
}

void print_human(const json& d) {
  std::printf("%s: Limner pack, format %s, %s bytes, %s sections\n", d["path"].get<std::string>().c_str(),
              d["format_version"].get<std::string>().c_str(), d["file_size"].dump().c_str(),
              d["section_count"].dump().c_str());
  std::printf("required features: %s   optional features: %s\n", d["required_features"].dump().c_str(),
              d["optional_features"].dump().c_str());
  std::printf("\n  #  kind  id  codec  type    ch  dims                      stored        raw           checksum\n");
  for (const auto& s : d["sections"]) {
    std::string dims;
    for (const auto& v : s["dims"]) {
      if (!dims.empty()) dims.push_back('x');
      dims.append(v.dump());
    }
    std::printf("%3s  %-4s %3s  %-5s  %-6s  %2s  %-24s  %-12s  %-12s  %s\n", s["index"].dump().c_str(),
                s["kind"].get<std::string>().c_str(), s["id"].dump().c_str(), s["codec"].get<std::string>().c_str(),
                s["element_type"].get<std::string>().c_str(), s["channels"].dump().c_str(), dims.c_str(),
                s["stored_size"].dump().c_str(), s["raw_size"].dump().c_str(),
                s["checksum"].get<std::string>().c_str());
  }
  if (d.contains("atlas") && d["atlas"].contains("error")) {
    std::printf("\natlas: %s\n", d["atlas"]["error"].get<std::string>().c_str());
  } else if (d.contains("atlas")) {
    const auto& a = d["atlas"];
    std::printf("\natlas: slot size %s, %s sets, %s colours per axis, %s layers per set, gutter %s\n",
                a["slot_size"].dump().c_str(), a["sets"].dump().c_str(), a["colours"].dump().c_str(),
                a["layers_per_set"].dump().c_str(), a["gutter"].dump().c_str());
  }
  if (d.contains("tiling") && d["tiling"].contains("error")) {
    std::printf("tiling: %s\n", d["tiling"]["error"].get<std::string>().c_str());
  } else if (d.contains("tiling")) {
    const auto& t = d["tiling"];
    std::printf("tiling: %s cells%s, %s colours per axis (%s cubes), seed %s, neighbouring faces match\n",
                num(t["dims"]).c_str(), t.value("oblique", false) ? " (oblique)" : "", t["colours"].dump().c_str(),
                t["cube_count"].dump().c_str(), t["seed"].dump().c_str());
  }
  if (d.contains("objects_error")) std::printf("\nobjects: %s\n", d["objects_error"].get<std::string>().c_str());
  if (d.contains("objects")) {
    std::printf("\nobjects:\n");
    for (const auto& o : d["objects"])
      std::printf(
          "  label %-4s %-20s %-8s scale %-6s ambient %-5s diffuse %-5s opacity %-5s silhouette %s x %s  set %s C %s "
          "tf %s source %s\n",
          num(o["label"]).c_str(), o["name"].get<std::string>().c_str(),
          o["visible"].get<bool>() ? "visible" : "hidden", num(o["render_scale"]).c_str(), num(o["ambient"]).c_str(),
          num(o["diffuse"]).c_str(), num(o["opacity"]).c_str(), num(o["silhouette_rgb"]).c_str(),
          num(o["silhouette_strength"]).c_str(), num(o["atlas_set"]).c_str(), num(o["cube_size"]).c_str(),
          num(o["opacity_tf"]).c_str(), num(o["texture_source"]).c_str());
  }
  const auto& cubes = d["cube_faces"]["cubes"];
  if (cubes.size() <= 256) {
    std::printf("\ncube faces (%s colours per axis):\n  index  -x +x -y +y -z +z\n",
                d["cube_faces"]["colours"].dump().c_str());
    for (const auto& c : cubes)
      std::printf("  %5s  %2s %2s %2s %2s %2s %2s\n", c["index"].dump().c_str(), c["-x"].dump().c_str(),
                  c["+x"].dump().c_str(), c["-y"].dump().c_str(), c["+y"].dump().c_str(), c["-z"].dump().c_str(),
                  c["+z"].dump().c_str());
  }
  if (d.contains("views")) {
    std::printf("\nviews (render --view NAME):\n");
    for (const auto& v : d["views"])
      std::printf("  %-32s %s\n", v["name"].get<std::string>().c_str(), v["mode"].get<std::string>().c_str());
  }
  if (d.contains("views_error")) std::printf("\nviews: %s\n", d["views_error"].get<std::string>().c_str());
  if (d.contains("meta")) std::printf("\nmeta:\n%s\n", dump(d["meta"]).c_str());
  if (d.contains("meta_error")) std::printf("\nmeta: %s\n", d["meta_error"].get<std::string>().c_str());
}

void report_error(const std::string& command, const Error& e, bool as_json, const std::string& path) {
  if (as_json)
    std::printf("%s\n", dump(json{{"path", path},
                                  {"valid", false},
                                  {"error", errc_name(e.code)},
                                  {"message", e.message},
                                  {"exit_code", exit_code_for(e.code)}})
                            .c_str());
  else
    std::fprintf(stderr, "limner-play %s: %s: %s\n", command.c_str(), errc_name(e.code), e.message.c_str());
}

struct Options {
  std::string path;
  bool json = false;
};

}  // namespace

void register_info(CLI::App& app, int& exit_code) {
  auto info_opts = std::make_shared<Options>();
  auto* info = app.add_subcommand("info", "Print what a pack holds: header, sections, objects, atlas, tiling, cubes");
  info->add_option("pack", info_opts->path, "the .limner pack")->required();
  info->add_flag("--json", info_opts->json, "machine-readable output");
  info->callback([info_opts, &exit_code] {
    auto reader = PackReader::open(info_opts->path);
    if (!reader) {
      report_error("info", reader.error(), info_opts->json, info_opts->path);
      exit_code = exit_code_for(reader.error().code);
      return;
    }
    auto d = describe(*reader);
    if (!d) {
      report_error("info", d.error(), info_opts->json, info_opts->path);
      exit_code = exit_code_for(d.error().code);
      return;
    }
    if (info_opts->json)
      std::printf("%s\n", dump(*d).c_str());
    else
      print_human(*d);
    exit_code = 0;
  });

  auto val_opts = std::make_shared<Options>();
  auto* validate = app.add_subcommand(
      "validate", "Check a pack completely (exit 0 sound, 3 unreadable, 4 malformed, 5 newer version or feature)");
  validate->add_option("pack", val_opts->path, "the .limner pack")->required();
  validate->add_flag("--json", val_opts->json, "machine-readable output");
  validate->callback([val_opts, &exit_code] {
    auto reader = PackReader::open(val_opts->path);
    Status status = reader ? reader->validate() : Status(reader.error());
    if (status) {  // the VIEW schema: format/ does not parse JSON, the tool does (SPEC.md "VIEW")
      auto set = views::read_views(*reader);
      if (!set && set.error().code == Errc::unsupported_version)  // a newer schema: not ours to judge
        std::fprintf(stderr, "limner-play: validate: warning: %s\n", set.error().message.c_str());
      else if (!set)
        status = make_error(Errc::corrupt, set.error().message);
    }
    if (!status) {
      Error e = status.error();
      if (reader) e.message = val_opts->path + ": " + e.message;
      report_error("validate", e, val_opts->json, val_opts->path);
      exit_code = exit_code_for(e.code);
      return;
    }
    const pack::FileHeader& h = reader->header();
    const std::string version = std::to_string(h.version_major) + "." + std::to_string(h.version_minor);
    if (val_opts->json)
      std::printf("%s\n", dump(json{{"path", val_opts->path},
                                    {"valid", true},
                                    {"format_version", version},
                                    {"section_count", h.section_count},
                                    {"exit_code", 0}})
                              .c_str());
    else
      std::printf("%s: sound (format %s, %u sections, %" PRIu64 " bytes)\n", val_opts->path.c_str(), version.c_str(),
                  h.section_count, h.file_size);
    exit_code = 0;
  });
}

}  // namespace limner::play

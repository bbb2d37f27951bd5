// The transfer report (JSON) and the histogram plot (SVG, like the paper's Fig. 3 g, h).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "limner/color_transfer.h"

namespace limner {
namespace {

nlohmann::json fit_json(const ColorFit& fit) {
  nlohmann::json clusters = nlohmann::json::array();
  for (const auto& c : fit.clusters) {
    nlohmann::json j;
    j["area"] = c.area;
    j["mean"] = fit.channels == 1 ? nlohmann::json{c.mean[0]} : nlohmann::json{c.mean[0], c.mean[1], c.mean[2]};
    j["sigma"] = fit.channels == 1 ? nlohmann::json{c.sigma[0]} : nlohmann::json{c.sigma[0], c.sigma[1], c.sigma[2]};
    clusters.push_back(j);
  }
  nlohmann::json j;
  j["channels"] = fit.channels == 1 ? nlohmann::json{"l"} : nlohmann::json{"l", "alpha", "beta"};
  j["clusters"] = clusters;
  j["fit_error"] = fit.fit_error;
  j["reached_threshold"] = fit.reached_threshold;
  j["samples"] = fit.sample_count;
  nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
  for (int c = 0; c < fit.channels; ++c) lo.push_back(fit.range_min[c]), hi.push_back(fit.range_max[c]);
  j["range_min"] = lo;
  j["range_max"] = hi;
  return j;
}

double normal_cdf(double z) { return 0.5 * std::erfc(-z * 0.7071067811865476); }

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.2f", v);
  return b;
}

// One panel: histogram of channel j in blue, each cluster's quantized Gaussian in its own colour,
// their sum dashed.
void draw_panel(std::ostringstream& svg, const ColorFit& fit, int j, double x0, double y0, double w, double h,
                const std::string& title) {
  static const char* kColours[] = {"#d62728", "#000000", "#2ca02c", "#ff7f0e", "#9467bd",
                                   "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
  const auto& hist = fit.histogram[j];
  const int bins = static_cast<int>(hist.size());
  const double lo = fit.range_min[j], width = (fit.range_max[j] - fit.range_min[j]) / std::max(bins, 1);
  std::vector<std::vector<double>> curves;
  std::vector<double> sum(bins, 0.0);
  for (const auto& c : fit.clusters) {
    std::vector<double> curve(bins);
    for (int b = 0; b < bins; ++b) {
      const double a = lo + width * b, e = a + width;
      curve[b] = c.area * (normal_cdf((e - c.mean[j]) / c.sigma[j]) - normal_cdf((a - c.mean[j]) / c.sigma[j]));
      sum[b] += curve[b];
    }
    curves.push_back(std::move(curve));
  }
  double top = 1e-12;
  for (int b = 0; b < bins; ++b) top = std::max({top, double(hist[b]), sum[b]});
  svg << "<rect x='" << x0 << "' y='" << y0 << "' width='" << w << "' height='" << h
      << "' fill='white' stroke='#999'/>\n";
  svg << "<text x='" << x0 + 4 << "' y='" << y0 + 14 << "' font-size='12'>" << title << "</text>\n";
  svg << "<text x='" << x0 << "' y='" << y0 + h + 14 << "' font-size='10'>" << fmt(fit.range_min[j]) << "</text>\n";
  svg << "<text x='" << x0 + w << "' y='" << y0 + h + 14 << "' font-size='10' text-anchor='end'>"
      << fmt(fit.range_max[j]) << "</text>\n";
  const double bw = w / std::max(bins, 1);
  for (int b = 0; b < bins; ++b) {
    const double bh = hist[b] / top * (h - 20);
    svg << "<rect x='" << x0 + b * bw << "' y='" << y0 + h - bh << "' width='" << bw << "' height='" << bh
        << "' fill='#6baed6'/>\n";
  }
  auto polyline = [&](const std::vector<double>& v, const char* colour, const char* extra) {
    svg << "<polyline fill='none' stroke='" << colour << "' stroke-width='1.5' " << extra << " points='";
    for (int b = 0; b < bins; ++b) svg << x0 + (b + 0.5) * bw << "," << y0 + h - v[b] / top * (h - 20) << " ";
    svg << "'/>\n";
  };
  for (size_t k = 0; k < curves.size(); ++k) polyline(curves[k], kColours[k % 10], "");
  polyline(sum, "#555", "stroke-dasharray='4 3'");
}

}  // namespace

std::string transfer_report_json(const TransferReport& r) {
  nlohmann::json j;
  j["method"] = r.method == TransferOptions::Method::clusters ? "clusters" : "reinhard";
  j["colour_space"] = "l-alpha-beta (Reinhard et al. 2001)";
  j["source"] = fit_json(r.source);
  j["source"]["scalar"] = r.source_is_scalar;
  if (r.source_is_scalar) j["source"]["scalar_range"] = {r.source_scalar_min, r.source_scalar_max};
  j["source"]["region_voxels"] = r.region_voxels;
  j["example"] = fit_json(r.example);
  j["example"]["pixels"] = r.example_pixels;
  j["mapping"]["source_to_example"] = r.mapping.source_to_example;
  j["mapping"]["groups"] = r.mapping.groups;
  j["mapping"]["error"] = r.mapping.error;
  j["mapping"]["search"] = r.mapping.search;
  j["seconds"]["fit"] = r.fit_seconds;
  j["seconds"]["transfer"] = r.transfer_seconds;
  return j.dump(2) + "\n";
}

std::string transfer_plot_svg(const TransferReport& r) {
  const double w = 300, h = 170, pad = 30;
  const int columns = 3;
  std::ostringstream svg;
  const double total_w = pad + columns * (w + pad), total_h = pad + 2 * (h + pad + 10);
  svg << "<svg xmlns='http://www.w3.org/2000/svg' width='" << total_w << "' height='" << total_h
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='#f7f7f7'/>\n";
  static const char* kNames[] = {"l", "alpha", "beta"};
  const ColorFit* fits[2] = {&r.source, &r.example};
  const char* rows[2] = {"source", "example"};
  for (int row = 0; row < 2; ++row) {
    const ColorFit& fit = *fits[row];
    for (int j = 0; j < fit.channels; ++j) {
      const std::string title = std::string(rows[row]) + " " + kNames[j] + " (" + std::to_string(fit.clusters.size()) +
                                " clusters, error " + fmt(fit.fit_error) + ")";
      draw_panel(svg, fit, j, pad + j * (w + pad), pad + row * (h + pad + 10), w, h, title);
    }
  }
  svg << "</svg>\n";
  return svg.str();
}

}  // namespace limner

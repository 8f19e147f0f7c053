// vkgesture chart: columns of a CSV file as a line or scatter chart (render/chart.h), the
// same charts train draws its loss curve with; for experiment tables such as docs/metrics.md's
// noise study (sigma.png).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "io/error.h"
#include "render/chart.h"
#include "tools/commands.h"

namespace vkg::cli {
namespace {

struct ChartOptions {
  std::string csv, out, x, series, title, x_label, y_label;
  std::vector<std::string> y;
  bool markers = false;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string f; std::getline(in, f, ',');) fields.push_back(f);
  if (!line.empty() && line.back() == ',') fields.emplace_back();
  return fields;
}

size_t column(const std::vector<std::string>& header, const std::string& name,
              const std::string& csv) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw InputError(csv + ": no column '" + name + "' in its header");
  return size_t(it - header.begin());
}

double number(const std::string& field, const std::string& csv, size_t line) {
  char* end = nullptr;
  const double v = std::strtod(field.c_str(), &end);
  if (field.empty() || *end != '\0' || !std::isfinite(v))
    throw InputError(csv + ": line " + std::to_string(line) + ": '" + field +
                     "' is not a finite number");
  return v;
}

void run_chart(const ChartOptions& o) {
  std::ifstream in(o.csv);
  if (!in) throw InputError(o.csv + ": cannot be read");
  std::string line;
  if (!std::getline(in, line)) throw InputError(o.csv + ": empty, expected a header line");
  const std::vector<std::string> header = split(line);
  const size_t x = column(header, o.x, o.csv);
  std::vector<size_t> ys;
  for (const std::string& y : o.y) ys.push_back(column(header, y, o.csv));
  const bool grouped = !o.series.empty();
  const size_t group = grouped ? column(header, o.series, o.csv) : 0;

  static constexpr std::array<std::array<uint8_t, 3>, 6> kColours{
      {{214, 96, 40}, {40, 110, 200}, {40, 160, 80}, {150, 60, 170}, {200, 160, 30}, {90, 90, 90}}};
  std::map<std::string, size_t> index;  // series name -> position in chart.series
  render::Chart chart;
  chart.title = o.title;
  chart.x_label = o.x_label.empty() ? o.x : o.x_label;
  chart.y_label = o.y_label.empty() ? (o.y.size() == 1 ? o.y[0] : "") : o.y_label;
  for (size_t n = 2; std::getline(in, line); ++n) {
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    if (f.size() != header.size())
      throw InputError(o.csv + ": line " + std::to_string(n) + " has " + std::to_string(f.size()) +
                       " fields, the header " + std::to_string(header.size()));
    for (size_t k = 0; k < ys.size(); ++k) {
      std::string name = grouped && ys.size() == 1 ? std::string() : o.y[k];
      if (grouped)
        name.append(name.empty() ? "" : ", ").append(o.series).append(" ").append(f[group]);
      auto [it, added] = index.emplace(name, chart.series.size());
      if (added) {
        const auto rgb = kColours[chart.series.size() % kColours.size()];
        chart.series.push_back({name, rgb, {}, {}, o.markers, 2});
      }
      chart.series[it->second].x.push_back(number(f[x], o.csv, n));
      chart.series[it->second].y.push_back(number(f[ys[k]], o.csv, n));
    }
  }
  if (chart.series.empty()) throw InputError(o.csv + ": no data rows");
  render::write_chart(o.out, chart);
  std::printf("%s: %zu series from %s\n", o.out.c_str(), chart.series.size(), o.csv.c_str());
}

}  // namespace

void add_chart(CLI::App& app) {
  auto* cmd = app.add_subcommand("chart", "Columns of a CSV file as a chart (PNG)");
  auto o = std::make_shared<ChartOptions>();
  cmd->add_option("--csv", o->csv, "CSV file with a header line")->required();
  cmd->add_option("--x", o->x, "Column along x")->required();
  cmd->add_option("--y", o->y, "Column(s) along y (repeat for several)")->required();
  cmd->add_option("--series", o->series, "Column whose values split the rows into series");
  cmd->add_flag("--markers", o->markers, "A dot at every point (scatter charts)");
  cmd->add_option("--title", o->title, "Chart title");
  cmd->add_option("--x-label", o->x_label, "Label of the x axis (default: the column)");
  cmd->add_option("--y-label", o->y_label, "Label of the y axis");
  cmd->add_option("--out", o->out, "PNG file")->required();
  cmd->callback([o] { run_chart(*o); });
}

}  // namespace vkg::cli

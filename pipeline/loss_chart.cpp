#include "pipeline/loss_chart.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "render/chart.h"

namespace vkg::pipeline {

bool write_loss_chart(const std::filesystem::path& path, const gesture::TrainingLog& log,
                      const gesture::ValidationL1& mean_pose) {
  render::Chart chart;
  chart.title = "training: L1 in normalised units (validation: dots; mean pose: dashed)";
  chart.x_label = "step";
  chart.y_label = "L1";
  render::ChartSeries train{"training L1 (mean of parts)", {150, 150, 150}, {}, {}, false, 1};
  render::ChartSeries average{"training L1, 20-step average", {30, 30, 30}, {}, {}, false, 2};
  const std::array<std::array<uint8_t, 3>, 3> colours{
      {{214, 96, 40}, {40, 110, 200}, {40, 160, 80}}};
  const char* parts[] = {"face", "body", "hands"};
  std::vector<render::ChartSeries> validation;
  validation.reserve(3);
  for (int p = 0; p < 3; ++p)
    validation.push_back({std::string("validation ") + parts[p], colours[p], {}, {}, true, 2});
  // The columns of TrainingLog::kHeader: step, face, body, hands, …, val_face at 9.
  for (const std::string& row : log.rows()) {
    std::vector<double> v;
    std::stringstream fields(row);
    for (std::string f; std::getline(fields, f, ',');)
      v.push_back(f.empty() ? std::nan("") : std::strtod(f.c_str(), nullptr));
    if (v.size() < 12) continue;
    train.x.push_back(v[0]);
    train.y.push_back((v[1] + v[2] + v[3]) / 3);
    for (int p = 0; p < 3; ++p)
      if (std::isfinite(v[9 + p])) {
        validation[p].x.push_back(v[0]);
        validation[p].y.push_back(v[9 + p]);
      }
  }
  if (train.x.empty()) return false;
  double sum = 0;
  for (size_t i = 0; i < train.y.size(); ++i) {
    sum += train.y[i] - (i >= 20 ? train.y[i - 20] : 0);
    average.x.push_back(train.x[i]);
    average.y.push_back(sum / double(std::min<size_t>(i + 1, 20)));
  }
  chart.series = {train, average};
  for (auto& v : validation) chart.series.push_back(std::move(v));
  const double base[] = {mean_pose.face, mean_pose.body, mean_pose.hands};
  for (int p = 0; p < 3; ++p)
    chart.lines.push_back({std::string("mean pose ") + parts[p], colours[p], base[p]});
  render::write_chart(path, chart);
  return true;
}

}  // namespace vkg::pipeline

#include "gesture/training_log.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include "io/atomic_file.h"

namespace vkg::gesture {

TrainingLog TrainingLog::continued(const std::filesystem::path& path, int64_t step) {
  TrainingLog log;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    char* end = nullptr;
    const long long row_step = std::strtoll(line.c_str(), &end, 10);
    if (end != line.c_str() && *end == ',' && row_step <= step) log.rows_.push_back(line);
  }
  return log;
}

void TrainingLog::add(const TrainingRecord& record) {
  const Dr2Losses& l = record.losses;
  char row[400];
  int n = std::snprintf(row, sizeof row, "%lld,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,",
                        static_cast<long long>(record.step), l.face, l.body, l.hands, l.velocity,
                        l.first_x, l.first_y, l.gan_generator, l.gan_discriminator);
  if (const auto& v = record.validation)
    std::snprintf(row + n, sizeof row - size_t(n), "%.6f,%.6f,%.6f,%.2f", v->face, v->body,
                  v->hands, record.windows_per_second);
  else
    std::snprintf(row + n, sizeof row - size_t(n), ",,,0.00");
  rows_.push_back(row);
}

void TrainingLog::write(std::ostream& out) const {
  out << kHeader << "\n";
  for (const std::string& row : rows_) out << row << "\n";
}

void TrainingLog::write(const std::filesystem::path& path) const {
  io::write_file_atomic(path, [&](std::ostream& out) { write(out); });
}

}  // namespace vkg::gesture

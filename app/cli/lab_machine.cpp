// Which machine and load a lab run was made on (every chart prints it: the machine is shared).
#include <algorithm>
#include <ctime>
#include <fstream>
#include <sstream>
#include <thread>

#include "lab.h"

namespace cine::lab {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : 0.5 * (v[m - 1] + v[m]);
}

double process_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

nlohmann::json load_average() {
  std::ifstream f("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  f >> a >> b >> c;
  return nlohmann::json::array({a, b, c});
}

nlohmann::json machine_info() {
  std::string model = "unknown";
  std::ifstream cpu("/proc/cpuinfo");
  for (std::string line; std::getline(cpu, line);)
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 1);
      model.erase(0, model.find_first_not_of(' '));
      break;
    }
  return {{"nproc", std::max(1u, std::thread::hardware_concurrency())}, {"cpu_model", model},
          {"load_average_start", load_average()}};
}

bool LabOptions::wants_point(const std::string& label, bool is_default) const {
  if (points.empty() || is_default) return true;
  for (const std::string& p : points)
    if (label.find(p) != std::string::npos) return true;
  return false;
}

}  // namespace cine::lab

#include "test_support.h"

#include <unistd.h>

#include <algorithm>
#include <string>

namespace cine::test {

std::filesystem::path shared_data(const std::string& relative) {
  std::filesystem::path p = std::filesystem::path(CINE_SHARED_DATA_DIR) / relative;
  std::error_code ec;
  return std::filesystem::exists(p, ec) ? p : std::filesystem::path();
}

std::filesystem::path source_path(const std::string& relative) {
  return std::filesystem::path(CINE_SOURCE_DIR) / relative;
}

std::filesystem::path cli_binary() {
  return std::filesystem::path(CINE_TEST_TMP_DIR).parent_path() / "app" / "cinesplat-cli";
}

std::filesystem::path scratch_dir(const std::string& name) {
  // ctest runs each test in its own process, two at a time: the process id keeps two tests that
  // ask for the same name (e.g. through a shared helper) out of each other's files.
  std::filesystem::path p = std::filesystem::path(CINE_TEST_TMP_DIR) / (name + "." + std::to_string(::getpid()));
  std::filesystem::remove_all(p);
  std::filesystem::create_directories(p);
  return p;
}

double median(std::vector<double> values) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double build_slowdown() { return CINE_BUILD_SLOWDOWN; }

}  // namespace cine::test

#pragma once
// Running the editor under Xvfb for the scripted-session tests, and reading its screenshots.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cine/image.h"
#include "test_support.h"

namespace cine::test {

inline bool have_xvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

inline int run_editor(const std::string& args, const std::filesystem::path& log) {
  const std::string cmd = "xvfb-run -a -s \"-screen 0 1280x800x24\" " CINE_EDITOR_BINARY " " + args + " > " +
                          log.string() + " 2>&1";
  return std::system(cmd.c_str());
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A scratch folder with the demo plant project and (a link to) its scene.
inline std::filesystem::path plant_dir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = scratch_dir(name);
  fs::copy_file(source_path("assets/plant.cine.json"), dir / "plant.cine.json");
  fs::create_symlink(fs::absolute(source_path("assets/plant.ply")), dir / "plant.ply");
  return dir;
}

// Fraction of pixels in a window rectangle that satisfy `pred` (rgb in [0, 1]).
template <class Pred>
double fraction(const Image& im, int x0, int y0, int x1, int y1, Pred pred) {
  size_t n = 0, hit = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x, ++n) hit += pred(im.at(x, y, 0), im.at(x, y, 1), im.at(x, y, 2));
  return n ? double(hit) / double(n) : 0.0;
}

}  // namespace cine::test

// NeRF-synthetic and instant-ngp transforms files: camera-to-world matrices in OpenGL axes, with
// intrinsics either as camera_angle_x (NeRF) or fl_x/fl_y/cx/cy/w/h (instant-ngp, per frame or global).
#include <stb_image.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>

#include "cine/log.h"
#include "dataset_formats.h"
#include "json_file.h"

namespace cine::dataset_formats {
namespace {

using json_file::Json;
using json_file::Where;

// A per-frame value, else the file-level one, else nullopt.
Result<std::optional<double>> intrinsic(const Json& frame, const Where& fw, const Json& top, const Where& tw,
                                        const std::string& key) {
  auto v = json_file::optional_number(frame, fw, key);
  if (!v || *v) return v;
  return json_file::optional_number(top, tw, key);
}

Result<Eigen::Matrix4f> transform_matrix(const Json& frame, const Where& fw) {
  const Where w = fw / "transform_matrix";
  auto it = frame.find("transform_matrix");
  if (it == frame.end()) return w.error("missing (expected a 4x4 array of numbers)");
  const Json& m = *it;
  Eigen::Matrix4f c2w;
  bool ok = m.is_array() && m.size() == 4;
  for (size_t r = 0; ok && r < 4; ++r) {
    ok = m[r].is_array() && m[r].size() == 4;
    for (size_t c = 0; ok && c < 4; ++c) {
      ok = m[r][c].is_number() && std::isfinite(m[r][c].get<double>());
      if (ok) c2w(int(r), int(c)) = m[r][c].get<float>();
    }
  }
  if (!ok) return w.error("expected a 4x4 array of numbers");
  const Eigen::Matrix3f R = c2w.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3f::Identity(), 1e-2f) || R.determinant() < 0)
    return w.error("the upper-left 3x3 is not a rotation (scaled or mirrored camera-to-world matrix)");
  return c2w;
}

bool has_image_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

}  // namespace

Result<Dataset> load_transforms(const std::filesystem::path& json_path, const std::string& kind,
                                const DatasetOptions& options) {
  const std::string file = json_path.string();
  auto parsed = json_file::read(json_path);
  if (!parsed) return parsed.error();
  const Json& top = *parsed;
  const Where tw{file, ""};
  if (!top.is_object()) return tw.error("expected an object with 'frames'");
  auto frames_it = top.find("frames");
  if (frames_it == top.end() || !frames_it->is_array()) return (tw / "frames").error("expected an array of frames");
  for (const char* k : {"k1", "k2", "k3", "k4", "p1", "p2"}) {
    auto v = json_file::optional_number(top, tw, k);
    if (!v) return v.error();
    if (*v && **v != 0.0)
      return (tw / k).error("lens distortion is not supported: undistort the images first (e.g. with COLMAP's image_undistorter)");
  }

  Dataset d;
  d.kind = kind;
  d.root = std::filesystem::absolute(json_path.parent_path()).lexically_normal();
  d.background = options.background;
  d.downscale = options.downscale;
  size_t missing = 0;
  std::string first_missing;
  for (size_t i = 0; i < frames_it->size(); ++i) {
    const Json& frame = (*frames_it)[i];
    const Where fw = tw / "frames" / i;
    if (!frame.is_object()) return fw.error("expected an object");
    auto file_path = json_file::string(frame, fw, "file_path");
    if (!file_path) return file_path.error();
    std::filesystem::path image = d.root / *file_path;
    if (!has_image_extension(image)) image += ".png";  // NeRF-synthetic leaves the extension out
    image = image.lexically_normal();
    auto c2w = transform_matrix(frame, fw);
    if (!c2w) return c2w.error();

    int w = 0, h = 0;
    auto jw = intrinsic(frame, fw, top, tw, "w"), jh = intrinsic(frame, fw, top, tw, "h");
    if (!jw) return jw.error();
    if (!jh) return jh.error();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(image, ec)) {
      if (missing++ == 0) first_missing = image.string();
      continue;
    }
    if (*jw && *jh) {
      for (auto [v, key] : {std::pair{**jw, "w"}, std::pair{**jh, "h"}})
        if (!(v >= 1 && v <= 1e6) || v != std::floor(v))
          return (frame.contains(key) ? fw / key : tw / key).error("expected an image size in pixels (an integer 1..1000000)");
      w = int(**jw);
      h = int(**jh);
    } else {
      int c = 0;
      if (!stbi_info(image.string().c_str(), &w, &h, &c))
        return fail(image.string(), ": cannot read the image size (", stbi_failure_reason(), "), needed by ", file, fw.pointer);
    }
    if (w <= 0 || h <= 0) return (fw / "w").error("image size must be positive");
    if (w / options.downscale < 1 || h / options.downscale < 1)
      return fail(file, ": downscale factor ", options.downscale, " is larger than the ", w, "x", h, " image");

    auto fl_x = intrinsic(frame, fw, top, tw, "fl_x"), fl_y = intrinsic(frame, fw, top, tw, "fl_y");
    auto ax = intrinsic(frame, fw, top, tw, "camera_angle_x"), ay = intrinsic(frame, fw, top, tw, "camera_angle_y");
    auto cx = intrinsic(frame, fw, top, tw, "cx"), cy = intrinsic(frame, fw, top, tw, "cy");
    for (auto* r : {&fl_x, &fl_y, &ax, &ay, &cx, &cy})
      if (!*r) return r->error();
    double fx = 0, fy = 0;
    if (*fl_x) fx = **fl_x;
    else if (*ax) fx = 0.5 * w / std::tan(0.5 * **ax);
    else return fw.error("no focal length: expected fl_x or camera_angle_x here or at the top level");
    if (*fl_y) fy = **fl_y;
    else if (*ay) fy = 0.5 * h / std::tan(0.5 * **ay);
    else fy = fx;
    if (!(fx > 0) || !(fy > 0)) return fw.error("focal length must be positive");

    DatasetView view;
    view.name = image.stem().string();
    view.image_path = image;
    view.camera = Camera::from_opengl_c2w(*c2w, float(fx), float(fy), float(*cx ? **cx : 0.5 * w),
                                          float(*cy ? **cy : 0.5 * h), w, h)
                      .downscaled(options.downscale);
    d.views.push_back(std::move(view));
  }
  d.missing_images = missing;
  if (missing > 0)
    log::warning(file + ": skipped " + std::to_string(missing) + " of " + std::to_string(frames_it->size()) +
                 " frames whose image is missing (first: " + first_missing + ")");
  if (d.views.empty())
    return fail(file, ": no usable frames (", frames_it->size(), " listed, ", missing, " with a missing image)");
  return d;
}

}  // namespace cine::dataset_formats

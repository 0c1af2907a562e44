// NeRF-synthetic and instant-ngp transforms files: camera-to-world matrices in OpenGL axes, with
// intrinsics either as camera_angle_x (NeRF) or fl_x/fl_y/cx/cy/w/h (instant-ngp, per frame or global),
// and lens distortion as k1 k2 k3 k4 p1 p2 (radial-tangential, nerfstudio's polynomial k4) or, with
// is_fisheye (instant-ngp) or camera_model OPENCV_FISHEYE (nerfstudio), k1..k4 of a fisheye.
#include <stb_image.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include "cine/log.h"
#include "dataset/dataset_formats.h"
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
  bool shape = m.is_array() && m.size() == 4;
  for (size_t r = 0; shape && r < 4; ++r) shape = m[r].is_array() && m[r].size() == 4;
  if (!shape) return w.error("expected a 4x4 array of numbers");
  Eigen::Matrix4f c2w;
  for (size_t r = 0; r < 4; ++r)
    for (size_t c = 0; c < 4; ++c) {
      const Json& v = m[r][c];
      if (!v.is_number()) return (w / r / c).error(std::string("expected a number, found ") + v.type_name());
      if (!std::isfinite(v.get<double>())) return (w / r / c).error("expected a finite number");
      c2w(int(r), int(c)) = v.get<float>();
    }
  const Eigen::Matrix3f R = c2w.topLeftCorner<3, 3>();
  if (!(R.transpose() * R).isApprox(Eigen::Matrix3f::Identity(), 1e-2f) || R.determinant() < 0)
    return w.error("the upper-left 3x3 is not a rotation (scaled or mirrored camera-to-world matrix)");
  return c2w;
}

// The image size the file states for a frame (w and h, per frame or file-level), nullopt if absent.
Result<std::optional<std::pair<int, int>>> stated_size(const Json& frame, const Where& fw, const Json& top,
                                                       const Where& tw) {
  auto jw = intrinsic(frame, fw, top, tw, "w"), jh = intrinsic(frame, fw, top, tw, "h");
  if (!jw) return jw.error();
  if (!jh) return jh.error();
  if (!*jw || !*jh) return std::optional<std::pair<int, int>>();
  for (auto [v, key] : {std::pair{**jw, "w"}, std::pair{**jh, "h"}})
    if (!(v >= 1 && v <= 1e6) || v != std::floor(v))
      return (frame.contains(key) ? fw / key : tw / key).error("expected an image size in pixels (an integer 1..1000000)");
  return std::optional<std::pair<int, int>>(std::pair{int(**jw), int(**jh)});
}

// Whether the frame's intrinsics are in pixels (fl_x/fl_y/cx/cy) rather than angles only.
bool has_pixel_intrinsics(const Json& frame, const Json& top) {
  for (const char* k : {"fl_x", "fl_y", "cx", "cy"})
    if (frame.contains(k) || top.contains(k)) return true;
  return false;
}

// The camera of one frame whose image is w x h pixels: per-frame intrinsics override file-level ones.
Result<Camera> frame_camera(const Json& frame, const Where& fw, const Json& top, const Where& tw,
                            const Eigen::Matrix4f& c2w, int w, int h) {
  auto fl_x = intrinsic(frame, fw, top, tw, "fl_x"), fl_y = intrinsic(frame, fw, top, tw, "fl_y");
  auto ax = intrinsic(frame, fw, top, tw, "camera_angle_x"), ay = intrinsic(frame, fw, top, tw, "camera_angle_y");
  auto cx = intrinsic(frame, fw, top, tw, "cx"), cy = intrinsic(frame, fw, top, tw, "cy");
  for (auto* r : {&fl_x, &fl_y, &ax, &ay, &cx, &cy})
    if (!*r) return r->error();
  for (auto [angle, key] : {std::pair{&*ax, "camera_angle_x"}, std::pair{&*ay, "camera_angle_y"}})
    if (*angle && !(**angle > 0.0 && **angle < M_PI))
      return (frame.contains(key) ? fw / key : tw / key).error("expected a field of view in radians in (0, pi)");
  double fx = 0, fy = 0;
  if (*fl_x) fx = **fl_x;
  else if (*ax) fx = 0.5 * w / std::tan(0.5 * **ax);
  else return fw.error("no focal length: expected fl_x or camera_angle_x here or at the top level");
  if (*fl_y) fy = **fl_y;
  else if (*ay) fy = 0.5 * h / std::tan(0.5 * **ay);
  else fy = fx;
  if (!(fx > 0) || !(fy > 0)) return fw.error("focal length must be positive");
  return Camera::from_opengl_c2w(c2w, float(fx), float(fy), float(*cx ? **cx : 0.5 * w), float(*cy ? **cy : 0.5 * h),
                                 w, h);
}

// The parsed file, checked for what every frame needs: an object with a frames array.
Result<Json> read_transforms(const std::filesystem::path& json_path) {
  auto parsed = json_file::read(json_path);
  if (!parsed) return parsed.error();
  const Json& top = *parsed;
  const Where tw{json_path.string(), ""};
  if (!top.is_object()) return tw.error("expected an object with 'frames'");
  auto frames_it = top.find("frames");
  if (frames_it == top.end() || !frames_it->is_array()) return (tw / "frames").error("expected an array of frames");
  return parsed;
}

// A per-frame flag or string, else the file-level one: the JSON value and where it is, or null.
std::pair<const Json*, Where> setting(const Json& frame, const Where& fw, const Json& top, const Where& tw,
                                      const std::string& key) {
  if (auto it = frame.find(key); it != frame.end()) return {&*it, fw / key};
  if (auto it = top.find(key); it != top.end()) return {&*it, tw / key};
  return {nullptr, tw / key};
}

// The frame's lens: distortion coefficients per frame or file-level, the fisheye flags.
Result<LensDistortion> frame_lens(const Json& frame, const Where& fw, const Json& top, const Where& tw) {
  bool fisheye = false;
  if (auto [v, w] = setting(frame, fw, top, tw, "is_fisheye"); v) {
    if (!v->is_boolean()) return w.error(std::string("expected true or false, found ") + v->type_name());
    fisheye = v->get<bool>();
  }
  if (auto [v, w] = setting(frame, fw, top, tw, "camera_model"); v) {
    const std::string model = v->is_string() ? v->get<std::string>() : "";
    if (model == "OPENCV_FISHEYE") fisheye = true;
    else if (model != "OPENCV" && model != "PINHOLE" && model != "SIMPLE_PINHOLE")
      return w.error("unknown camera model '" + (v->is_string() ? model : std::string(v->type_name())) +
                     "' (expected OPENCV, OPENCV_FISHEYE, PINHOLE or SIMPLE_PINHOLE)");
  }
  for (const char* k : {"ftheta_p0", "ftheta_p1"})
    if (frame.contains(k) || top.contains(k))
      return (frame.contains(k) ? fw / k : tw / k).error("f-theta lenses are not supported (expected k1..k4, p1, p2)");
  LensDistortion lens;
  const char* keys[] = {"k1", "k2", "k3", "k4", "p1", "p2"};
  double v[6] = {0, 0, 0, 0, 0, 0};
  for (int i = 0; i < 6; ++i) {
    auto value = intrinsic(frame, fw, top, tw, keys[i]);
    if (!value) return value.error();
    if (*value) v[i] = **value;
  }
  if (fisheye) {
    if (v[4] != 0 || v[5] != 0)
      return (frame.contains("p1") || frame.contains("p2") ? fw : tw)
          .error("p1/p2 (tangential distortion) are set on a fisheye camera, which has none");
    lens.kind = LensDistortion::Kind::fisheye;
    lens.k = {v[0], v[1], v[2], v[3]};
  } else if (v[0] != 0 || v[1] != 0 || v[2] != 0 || v[3] != 0 || v[4] != 0 || v[5] != 0) {
    lens.kind = LensDistortion::Kind::radial_tangential;
    lens.k = {v[0], v[1], v[2], v[3]};
    lens.p1 = v[4], lens.p2 = v[5];
  }
  return lens;
}

// The frame's camera as training uses it: the pinhole camera its image is undistorted into when
// its lens is distorted (then *undistortion is set), else its own. `cache` keeps the last plan:
// the frames of one capture share their lens.
Result<Camera> pinhole_frame_camera(const Camera& camera, const LensDistortion& lens, const Where& fw,
                                    std::optional<Undistortion>* undistortion,
                                    std::optional<std::pair<DistortedCamera, std::optional<Undistortion>>>& cache) {
  DistortedCamera distorted{{camera.width, camera.height, camera.fx, camera.fy, camera.cx, camera.cy}, lens};
  if (!cache || !(cache->first == distorted)) {
    auto plan = plan_undistortion(distorted);
    if (!plan) return fw.error(plan.message());
    cache.emplace(distorted, *plan);
  }
  const auto& plan = cache->second;
  if (undistortion) *undistortion = plan;
  return view_camera(distorted, plan, camera.R, camera.t, 1);
}

bool has_image_extension(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg";
}

// A frame's image: file_path relative to the file's folder, ".png" added when it has no image extension.
std::filesystem::path frame_image(const std::filesystem::path& root, const std::string& file_path) {
  std::filesystem::path image = root / file_path;
  if (!has_image_extension(image)) image += ".png";  // NeRF-synthetic leaves the extension out
  return image.lexically_normal();
}

}  // namespace

Result<Dataset> load_transforms(const std::filesystem::path& json_path, const std::string& kind,
                                const DatasetOptions& options) {
  const std::string file = json_path.string();
  auto parsed = read_transforms(json_path);
  if (!parsed) return parsed.error();
  const Json& top = *parsed;
  const Where tw{file, ""};
  const Json& frames = top["frames"];

  Dataset d;
  d.kind = kind;
  d.root = std::filesystem::absolute(json_path.parent_path()).lexically_normal();
  d.background = options.background;
  d.downscale = options.downscale;
  d.masks = options.masks;
  d.alpha = options.alpha;
  std::vector<std::string> missing;
  std::optional<std::pair<DistortedCamera, std::optional<Undistortion>>> lens_cache;
  std::optional<std::tuple<int, int, size_t>> first_size;  // w, h, frame index
  for (size_t i = 0; i < frames.size(); ++i) {
    const Json& frame = frames[i];
    const Where fw = tw / "frames" / i;
    if (!frame.is_object()) return fw.error("expected an object");
    auto file_path = json_file::string(frame, fw, "file_path");
    if (!file_path) return file_path.error();
    const std::filesystem::path image = frame_image(d.root, *file_path);
    auto c2w = transform_matrix(frame, fw);
    if (!c2w) return c2w.error();
    auto size = stated_size(frame, fw, top, tw);
    if (!size) return size.error();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(image, ec)) {
      missing.push_back(image.string());
      continue;
    }
    int w = 0, h = 0;
    if (*size) {
      std::tie(w, h) = **size;
    } else {
      int c = 0;
      if (!stbi_info(image.string().c_str(), &w, &h, &c))
        return fail(image.string(), ": cannot read the image size (", stbi_failure_reason(), "), needed by ", file, fw.pointer);
    }
    if (w <= 0 || h <= 0) return (fw / "w").error("image size must be positive");
    if (!first_size) first_size.emplace(w, h, i);
    if (auto [w0, h0, i0] = *first_size; w != w0 || h != h0)
      return fw.error("frame is " + std::to_string(w) + "x" + std::to_string(h) + " (" + image.string() + ") but /frames/" +
                      std::to_string(i0) + " is " + std::to_string(w0) + "x" + std::to_string(h0) +
                      ": all frames of a transforms file must have one size (resize the images or split the file)");
    if (w / options.downscale < 1 || h / options.downscale < 1)
      return fail(file, ": downscale factor ", options.downscale, " is larger than the ", w, "x", h, " image");
    auto camera = frame_camera(frame, fw, top, tw, *c2w, w, h);
    if (!camera) return camera.error();
    auto lens = frame_lens(frame, fw, top, tw);
    if (!lens) return lens.error();

    DatasetView view;
    view.name = image.stem().string();
    view.image_path = image;
    auto pinhole = pinhole_frame_camera(*camera, *lens, fw, &view.undistortion, lens_cache);
    if (!pinhole) return pinhole.error();
    view.camera = pinhole->downscaled(options.downscale);
    if (auto it = frame.find("mask_path"); it != frame.end()) {
      if (!it->is_string()) return (fw / "mask_path").error(std::string("expected a string, found ") + it->type_name());
      view.mask_path = (d.root / it->get<std::string>()).lexically_normal();
      if (!std::filesystem::is_regular_file(view.mask_path, ec))
        return (fw / "mask_path").error("mask " + view.mask_path.string() + " does not exist");
    } else {
      view.mask_path = find_mask(d.root, image.filename());
    }
    d.views.push_back(std::move(view));
  }
  d.missing_images = missing.size();
  if (auto s = report_missing(file, missing, frames.size(), options); !s) return s.error();
  if (d.views.empty())
    return fail(file, ": no usable frames (", frames.size(), " listed, ", missing.size(), " with a missing image)");
  return d;
}

}  // namespace cine::dataset_formats

namespace cine {

Result<Camera> transforms_frame_camera(const std::filesystem::path& json_path, int frame_index, int width, int height) {
  using namespace dataset_formats;
  auto parsed = read_transforms(json_path);
  if (!parsed) return parsed.error();
  const Json& top = *parsed;
  const Where tw{json_path.string(), ""};
  const Json& frames = top["frames"];
  if (frame_index < 0 || size_t(frame_index) >= frames.size())
    return (tw / "frames" / std::to_string(frame_index))
        .error("no such frame (the file has " + std::to_string(frames.size()) + " frames)");
  const Json& frame = frames[size_t(frame_index)];
  const Where fw = tw / "frames" / size_t(frame_index);
  if (!frame.is_object()) return fw.error("expected an object");
  auto c2w = transform_matrix(frame, fw);
  if (!c2w) return c2w.error();

  // The frame's own size: stated in the file, else its image's header (the image need not exist).
  auto stated = stated_size(frame, fw, top, tw);
  if (!stated) return stated.error();
  std::optional<std::pair<int, int>> native = *stated;
  if (!native && frame.contains("file_path") && frame["file_path"].is_string()) {
    const auto image = frame_image(json_path.parent_path(), frame["file_path"].get<std::string>());
    int w = 0, h = 0, c = 0;
    if (stbi_info(image.string().c_str(), &w, &h, &c) && w > 0 && h > 0) native = std::pair{w, h};
  }
  const bool requested = width > 0 && height > 0;
  // Angles give the focal length at any size (square pixels unless camera_angle_y says otherwise);
  // pixel intrinsics belong to the frame's own size and are scaled from it.
  auto lens = frame_lens(frame, fw, top, tw);
  if (!lens) return lens.error();
  std::optional<std::pair<DistortedCamera, std::optional<Undistortion>>> cache;
  // A distorted lens is undistorted at the frame's own size, as load_dataset does, then resized.
  if (native && requested && (has_pixel_intrinsics(frame, top) || !lens->is_identity())) {
    auto camera = frame_camera(frame, fw, top, tw, *c2w, native->first, native->second);
    if (!camera) return camera.error();
    auto pinhole = pinhole_frame_camera(*camera, *lens, fw, nullptr, cache);
    if (!pinhole) return pinhole.error();
    return pinhole->resized(width, height);
  }
  const auto [w, h] = requested ? std::pair{width, height} : native.value_or(std::pair{800, 800});
  auto camera = frame_camera(frame, fw, top, tw, *c2w, w, h);
  if (!camera) return camera.error();
  return pinhole_frame_camera(*camera, *lens, fw, nullptr, cache);
}

}  // namespace cine

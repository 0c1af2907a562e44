#include "cine/project/export_camera.h"

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "cine/default_view.h"
#include "cine/project/project_keys.h"

namespace cine {

ViewSpec project_view(const CameraSettings& camera, const SplatScene& scene) {
  if (!camera.automatic) return {camera.eye, camera.target, camera.up, camera.fov_y_deg};
  const Aabb box = robust_bounds(scene);
  // three_quarter_view looks at the box centre; the eye is its camera centre (size-independent).
  const Camera c = three_quarter_view(box, 64, 64, camera.fov_y_deg, camera.up);
  return {c.center(), box.center(), camera.up.normalized(), camera.fov_y_deg};
}

Camera project_camera(const CameraSettings& camera, const SplatScene& scene, int width, int height) {
  if (camera.automatic) return three_quarter_view(robust_bounds(scene), width, height, camera.fov_y_deg, camera.up);
  return Camera::look_at(camera.eye, camera.target, camera.up, camera.fov_y_deg, width, height);
}

const char* export_camera_mode_name(ExportCameraSettings::Mode mode) {
  switch (mode) {
    case ExportCameraSettings::Mode::project: return "project";
    case ExportCameraSettings::Mode::view: return "view";
    case ExportCameraSettings::Mode::orbit: return "orbit";
    case ExportCameraSettings::Mode::dolly: return "dolly";
  }
  return "?";
}

Result<ExportCameraSettings::Mode> parse_export_camera_mode(const std::string& text, const std::string& what) {
  using M = ExportCameraSettings::Mode;
  for (M m : {M::project, M::view, M::orbit, M::dolly})
    if (text == export_camera_mode_name(m)) return m;
  return fail(what, ": expected \"project\", \"view\", \"orbit\" or \"dolly\", found \"", text, "\"");
}

Status check_export_camera(const ExportCameraSettings& s, const std::string& what) {
  using M = ExportCameraSettings::Mode;
  if (s.mode == M::view && !s.has_view) return fail(what, ": mode \"view\" needs a view (eye, target, up, fov_y_deg)");
  if (auto st = check_export_camera_params(s); !st) return fail(what, ": ", st.message());  // the project file's ranges
  if (s.has_view && !((s.eye - s.target).norm() > 0)) return fail(what, ": eye: expected a point other than the target");
  return ok_status();
}

ExportCameraPath export_camera_path(const ExportCameraSettings& settings, const CameraSettings& project_camera_settings,
                                    const SplatScene& scene) {
  ExportCameraPath path;
  path.settings = settings;
  using M = ExportCameraSettings::Mode;
  if (settings.has_view && settings.mode != M::project) {
    path.start = {settings.eye, settings.target, settings.up, settings.fov_y_deg};
    return path;
  }
  path.automatic = project_camera_settings.automatic && settings.mode == M::project;
  if (path.automatic) {
    path.box = robust_bounds(scene);
    path.start.fov_y_deg = project_camera_settings.fov_y_deg;
    path.start.up = project_camera_settings.up;
  } else {
    path.start = project_view(project_camera_settings, scene);
  }
  return path;
}

Camera ExportCameraPath::camera(int frame, int frames, int width, int height) const {
  using M = ExportCameraSettings::Mode;
  if (automatic) return three_quarter_view(box, width, height, start.fov_y_deg, start.up);
  const double phase = frames > 0 ? double(frame) / double(frames) : 0.0;  // [0, 1): the video's progress
  const Eigen::Vector3f offset = start.eye - start.target;
  Eigen::Vector3f eye = start.eye;
  if (settings.mode == M::orbit && frame != 0) {
    const double turns = settings.orbit_degrees / 360.0;
    const bool whole = std::abs(turns - std::round(turns)) < 1e-9;
    const double degrees = whole ? settings.orbit_degrees * phase
                                 : 0.5 * settings.orbit_degrees * std::sin(2 * std::numbers::pi * phase);
    const Eigen::AngleAxisf turn(float(degrees * std::numbers::pi / 180.0), start.up.normalized());
    eye = start.target + turn * offset;
  } else if (settings.mode == M::dolly && frame != 0) {
    const double in = settings.dolly * 0.5 * (1.0 - std::cos(2 * std::numbers::pi * phase));
    eye = start.target + float(1.0 - in) * offset;
  }
  return Camera::look_at(eye, start.target, start.up, start.fov_y_deg, width, height);
}

}  // namespace cine

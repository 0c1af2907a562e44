#pragma once
// The camera of each frame of an exported video: the project's camera, a given view, or a slow orbit
// or dolly of either while the loop plays. Every path returns to its start at the end of the video,
// so the exported loop stays seamless: an orbit of 360 degrees (or a multiple) turns at constant
// speed; a smaller one swings back and forth, +-degrees/2 around the start, sinusoidally; a dolly
// moves toward the target by `dolly` of the distance at mid-video and back (1 - cos easing).
#include <Eigen/Core>
#include <string>

#include "cine/camera.h"
#include "cine/project/project.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

// A look-at description of a camera.
struct ViewSpec {
  Eigen::Vector3f eye = Eigen::Vector3f::Zero(), target = Eigen::Vector3f::Zero(), up = Eigen::Vector3f::UnitZ();
  float fov_y_deg = 40.f;
  Camera camera(int width, int height) const { return Camera::look_at(eye, target, up, fov_y_deg, width, height); }
};

// The project's camera: the 3/4 view that frames the scene (robust bounds) when automatic, else
// its eye / target / up / fov.
ViewSpec project_view(const CameraSettings& camera, const SplatScene& scene);
Camera project_camera(const CameraSettings& camera, const SplatScene& scene, int width, int height);

// "project" | "view" | "orbit" | "dolly".
const char* export_camera_mode_name(ExportCameraSettings::Mode mode);
Result<ExportCameraSettings::Mode> parse_export_camera_mode(const std::string& text, const std::string& what);
// Range checks of the settings (the message names `what`, e.g. "/export/camera").
Status check_export_camera(const ExportCameraSettings& settings, const std::string& what);

// The cameras of one export, set up once (the automatic view's robust bounds sort the scene).
struct ExportCameraPath {
  ExportCameraSettings settings;
  ViewSpec start;           // where orbit / dolly start; the view of `view` and of a fixed project camera
  bool automatic = false;   // mode project with the automatic camera: three_quarter_view(box)
  Aabb box;
  // Frame `frame` of `frames` (0 <= frame < frames) of the video.
  Camera camera(int frame, int frames, int width, int height) const;
};
ExportCameraPath export_camera_path(const ExportCameraSettings& settings, const CameraSettings& project_camera_settings,
                                    const SplatScene& scene);

}  // namespace cine

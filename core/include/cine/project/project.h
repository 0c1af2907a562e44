#pragma once
// The project file (*.cine.json): the one description of a cinemagraph that the editor and the CLI
// both read and write. Versioned; validated with errors that name the file, the JSON path and what
// was expected ("plant.cine.json: /fields/0/strength: expected a number >= 0, found \"strong\"").
// The format is documented in docs/project.md.
#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "cine/physics/loop.h"
#include "cine/result.h"
#include "cine/physics/sim.h"
#include "cine/physics/relaxed_posing.h"
#include "cine/physics/secondary_motion.h"
#include "cine/physics/skinning.h"

namespace cine {

// Version 2 adds `anchor_mask` (the freeze brush's Gaussians); version 1 files are still read.
inline constexpr int kProjectVersion = 2;

struct CameraSettings {
  bool automatic = true;                      // the default 3/4 view that frames the scene
  Eigen::Vector3f eye = Eigen::Vector3f(3, 3, 2), target = Eigen::Vector3f::Zero(), up = Eigen::Vector3f::UnitZ();
  float fov_y_deg = 40.f;
};

struct RenderSettings {
  int width = 900, height = 900;              // paper: 900 x 900
  Eigen::Vector3f background = Eigen::Vector3f::Ones();
};

// The camera of an exported video (cine/project/export_camera.h says how each moves).
struct ExportCameraSettings {
  enum class Mode { project, view, orbit, dolly } mode = Mode::project;
  // A given view (the editor's current one): used by `view`, and as the start of orbit / dolly
  // when has_view; without it they start from the project's camera.
  bool has_view = false;
  Eigen::Vector3f eye = Eigen::Vector3f(3, 3, 2), target = Eigen::Vector3f::Zero(), up = Eigen::Vector3f::UnitZ();
  float fov_y_deg = 40.f;
  double orbit_degrees = 360.0;  // orbit: 360 (a multiple) turns at constant speed; less swings +-degrees/2
  double dolly = 0.2;            // dolly: moves in by this fraction of the distance and back, in (0, 0.9]
};

struct ExportSettings {
  std::string path = "loop.mp4";              // relative to the project file's folder
  int crf = 18;
  int width = 0, height = 0;                  // 0: the render size
  int frames = 0;                             // 0: one loop; more repeat the loop
  ExportCameraSettings camera;
};

// How the simulated cluster poses move the Gaussians (docs/physics.md, choice 2).
// rigid (default): each Gaussian follows its own cluster; skinned: a blend of its own and the
// neighbouring clusters' transforms (cine/physics/skinning.h); affine: the same blend of the
// clusters' affine fits to their neighbours' motion (cine/physics/affine_posing.h); relaxed: the
// skinned blend, then a few sweeps of the per-Gaussian elastic network (cine/physics/relaxed_posing.h);
// secondary: each Gaussian follows its own cluster plus its own offset, simulated per Gaussian from
// its own field force and mass after the cluster loop (cine/physics/secondary_motion.h).
enum class PosingMode { rigid, skinned, affine, relaxed, secondary };
struct PosingSettings {
  PosingMode mode = PosingMode::rigid;
  SkinningParams skinning;  // kernel width of the blend when skinned, affine or relaxed
  RelaxParams relax;        // relaxed: sweeps per frame (the Gaussian graph's k is the model's graph.k)
  // secondary: Jacobi sweeps per step (the Gaussian graph's k is the model's graph.k). 8, not the
  // layer's own 2: in the lab's full run (docs/lab.md, the local-error goal) 8 sweeps meet the goal
  // on every scene and 2 miss it on the donut; sweeps cost simulation time only, not playback.
  SecondaryParams secondary{.sweeps = 8};
  // The skinning-weight blend between clusters (skinned, affine, relaxed); secondary poses rigidly.
  bool blended() const { return mode == PosingMode::skinned || mode == PosingMode::affine || mode == PosingMode::relaxed; }
};

struct Project {
  int version = kProjectVersion;
  std::string scene;                          // splat file, relative to the project file's folder
  ModelInputs model;                          // physics, clustering, graph, fields, anchors, pins
  LoopParams loop;
  PosingSettings posing;
  CameraSettings camera;
  RenderSettings render;
  ExportSettings export_settings;
};

// `label` names the source in messages (usually the file name).
Result<Project> project_from_json(const nlohmann::json& j, const std::string& label);
nlohmann::json project_to_json(const Project& p);

Result<Project> read_project(const std::filesystem::path& path);
// The file's text: project_to_json indented, arrays of numbers on one line (wrapped at 100 columns).
std::string project_text(const Project& p);
Status write_project(const std::filesystem::path& path, const Project& p);  // atomic

// Scene and export paths resolved against the project file's folder.
std::filesystem::path project_relative(const std::filesystem::path& project_path, const std::string& rel);

}  // namespace cine

#pragma once
// What each viewport view mode shows of the playing loop, as plain functions of the preview's
// Cinemagraph (its model has the clusters, masks, fields; its loop the poses), so they are tested
// without a window. Colours are in playback order (Cinemagraph::playback, what the viewport
// poses), from the colouring functions of cine/render/view_modes.h. The scales of the heat maps
// are fixed per loop, so a frame's colour can be compared with another's.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "cine/project/cinemagraph.h"
#include "cine/render/view_modes.h"
#include "cine/ui/editor_state.h"

namespace cine::ui {

// Per-loop ranges the heat maps and the legend use.
struct ModeScales {
  size_t clusters = 0, masked = 0;       // cluster count; anchored or pinned Gaussians
  double mass_lo = 0, mass_hi = 0;       // smallest and largest Gaussian mass
  double motion = 0;                     // largest displacement over the loop (sampled frames), scene units
  double force = 0;                      // strongest force on a Gaussian at rest (sampled times)
};
ModeScales mode_scales(const Cinemagraph& c, ViewMode mode);

// Simulated time of loop frame f (physics dt per frame), what the fields are evaluated at.
double frame_time(const Cinemagraph& c, int frame);

// (n x 3) colours of `mode` for loop frame `frame` posed as `posed` (playback order); empty for
// the colour mode. The force-arrow mode shows the splats dimmed under the glyphs.
std::vector<float> mode_colours(const Cinemagraph& c, ViewMode mode, const SplatScene& posed, int frame,
                                const ModeScales& scales);

// The force-arrow mode's glyphs: the fields of the loop's model at the frame's time (what the
// simulation samples: a painted field through its fit, an MLP through its bake) on a grid over the
// scene, `cells` per axis. Only field `only` when it is a valid index (the selected field).
std::vector<FieldGlyph> mode_glyphs(const Cinemagraph& c, int frame, int only, int cells = 10);

// One line of the viewport's legend: a swatch (or a ramp from `lo` to `hi`) and its text.
struct LegendLine {
  std::string text;
  Eigen::Vector3f lo = Eigen::Vector3f::Zero(), hi = Eigen::Vector3f::Zero();
  bool ramp = false;
};
std::vector<LegendLine> mode_legend(ViewMode mode, const ModeScales& scales);

// The picture a view mode renders: `posed` itself for the colour mode, else a recoloured copy.
// Keeps the scales and the colours that do not change from frame to frame (clusters, mask,
// mass) for the loop and mode they were computed for.
class ModePicture {
 public:
  // `loop`: an id of `c` (the preview's change id), new for every new loop.
  const SplatScene& of(const Cinemagraph& c, uint64_t loop, ViewMode mode, const SplatScene& posed, int frame);
  // The scales of the last loop and mode `of` was called for.
  const ModeScales& scales() const { return scales_; }
  ViewMode mode() const { return mode_; }

 private:
  uint64_t loop_ = ~uint64_t(0);
  ViewMode mode_ = ViewMode::colour;
  ModeScales scales_;
  std::vector<float> still_;  // colours of a mode that does not change over the loop
  SplatScene shown_;
};

}  // namespace cine::ui

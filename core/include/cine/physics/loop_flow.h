#pragma once
// The loop's average 2D motion seen from a camera, as a flow colour-wheel image (the paper's
// optical-flow figures, Figs. 2-3): for every Gaussian, its mean displacement from the rest pose
// over the loop's frames, projected into the image (a loop's mean velocity is 0 by construction,
// its mean displacement is where the forcing pushes). Hue = direction in the image (right red,
// up yellow-green, left cyan, down violet), saturation = magnitude over a scale (by default the
// 98th percentile of the seen pixels' magnitudes), white where nothing moves or nothing is seen.
#include <Eigen/Core>
#include <vector>

#include "cine/camera.h"
#include "cine/image.h"
#include "cine/physics/loop.h"
#include "cine/scene.h"

namespace cine {

struct LoopFlow {
  int width = 0, height = 0;
  std::vector<Eigen::Vector2f> flow;  // (height x width) pixels, x right, y down; 0 where empty
  std::vector<float> coverage;        // (height x width) summed weight of the Gaussians seen there
  float max_magnitude = 0;            // pixels
};

// `scene` is the one `model` was built on (its clustering labels index it). Each Gaussian in front
// of the camera adds its projected mean displacement to the pixels within its projected 2-sigma
// footprint (at most 8 pixels), weighted by its opacity, only where it lies within 2% of the scene
// size behind the nearest Gaussian there (so the front surface is what colours a pixel).
LoopFlow loop_flow(const SplatScene& scene, const PhysicsModel& model, const LoopTrajectory& loop, const Camera& camera);

// The per-frame motion (the paper's flow videos): entry f is the flow from frame f to frame f + 1
// (the last wraps to frame 0), splatted at frame f's positions, as loop_flow does. `loop.frames`
// entries.
std::vector<LoopFlow> loop_frame_flows(const SplatScene& scene, const PhysicsModel& model, const LoopTrajectory& loop,
                                       const Camera& camera);

// The colour wheel image (RGB, [0, 1]); `max_magnitude` <= 0: the 98th percentile of the flow's
// magnitudes over the pixels it sees (larger ones saturate).
Image flow_colour_image(const LoopFlow& flow, float max_magnitude = 0);
// One image per flow on one shared scale (the 98th percentile over every frame's seen pixels), so
// the colours of a flow video do not flicker from frame to frame.
std::vector<Image> flow_colour_images(const std::vector<LoopFlow>& flows);

}  // namespace cine

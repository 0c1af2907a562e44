#pragma once
// The editor's diagnostic views as pure functions: a colour per Gaussian (SuperGaussian clusters,
// the anchored / frozen mask, mass, motion of a loop frame), a scene recoloured with them that any
// renderer draws unchanged, and arrow glyphs that sample a force field on a grid.
// Colours are linear RGB in [0, 1], (n x 3) floats like SplatScene's arrays.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "cine/physics/fields.h"
#include "cine/scene.h"

namespace cine {

// A copy of `scene` at SH degree 0 whose DC term shows `rgb` (n x 3, in [0, 1]) from every
// direction; geometry and opacity unchanged, so posing the copy poses the view.
SplatScene recoloured(const SplatScene& scene, const std::vector<float>& rgb);

// A distinct, saturated colour per cluster id: hue from a hash of the id spread by the golden
// ratio, so consecutive ids (which are usually neighbours in space) never look alike.
Eigen::Vector3f cluster_colour(int cluster);
std::vector<float> cluster_colours(const std::vector<int>& label);

// Masked Gaussians (mask[i] != 0) in a flat highlight colour, the others in their own colour
// desaturated and darkened so that the mask reads at a glance.
inline const Eigen::Vector3f kMaskHighlight(0.15f, 0.55f, 1.0f);
std::vector<float> mask_colours(const SplatScene& scene, const std::vector<uint8_t>& mask);

// A perceptual heat ramp (dark blue -> teal -> yellow, viridis-like) at t in [0, 1] (clamped).
Eigen::Vector3f heat_colour(float t);
// values mapped linearly from [lo, hi] to the ramp.
std::vector<float> heat_colours(const std::vector<double>& values, double lo, double hi);

// Mass heat map: log10 of each Gaussian's mass mapped over the scene's [min, max] of it (masses
// span orders of magnitude; a linear map would show one hot Gaussian and the rest cold).
std::vector<float> mass_colours(const std::vector<double>& masses);

// Motion of a loop frame: |posed - rest| per Gaussian over `scale` (scene units mapped to the top
// of the ramp); scale <= 0 uses the frame's largest displacement.
std::vector<double> displacements(const SplatScene& rest, const SplatScene& posed);
std::vector<float> motion_colours(const SplatScene& rest, const SplatScene& posed, double scale = 0);

// Force-field heat map: |F(p_i, t)| of the fields at each Gaussian's centre over `scale` (<= 0: the
// strongest force on any Gaussian); zero force (outside every region) is the bottom of the ramp.
std::vector<double> field_magnitudes(const SplatScene& scene, const FieldSet& fields, double t);
std::vector<float> field_colours(const SplatScene& scene, const FieldSet& fields, double t, double scale = 0);

// One arrow of a field glyph view: from a grid point along the force, world units.
struct FieldGlyph {
  Eigen::Vector3f start = Eigen::Vector3f::Zero(), end = Eigen::Vector3f::Zero();
  float magnitude = 0;  // |force| at start, the field's units (for colouring)
};
// The fields sampled at time t on a cells^3 grid of cell centres spanning `box`; arrow lengths are
// scaled so the strongest is `max_length` (<= 0: one grid cell). Points where the force is zero
// (outside every region) give no glyph.
std::vector<FieldGlyph> field_glyphs(const FieldSet& fields, const Aabb& box, int cells, double t,
                                     float max_length = 0);

}  // namespace cine

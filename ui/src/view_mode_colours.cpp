#include "cine/ui/view_mode_colours.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "cine/physics/mass.h"

namespace cine::ui {

namespace {

// Playback-order copy of a per-Gaussian array in the scene's (file) order.
template <class T>
std::vector<T> in_playback_order(const Cinemagraph& c, const std::vector<T>& file_order) {
  std::vector<T> out(c.order.source.size());
  for (size_t j = 0; j < out.size(); ++j) out[j] = file_order[c.order.source[j]];
  return out;
}

// Anchored Gaussians and the members of pinned clusters: what never moves.
std::vector<uint8_t> frozen_mask(const Cinemagraph& c) {
  std::vector<uint8_t> mask(c.playback.size(), 0);
  for (size_t j = 0; j < mask.size(); ++j) {
    const uint32_t i = c.order.source[j];
    const int k = c.order.cluster_of[j];
    mask[j] = (i < c.model.anchored.size() && c.model.anchored[i]) ||
              (k >= 0 && size_t(k) < c.model.pinned.size() && c.model.pinned[size_t(k)]);
  }
  return mask;
}

std::vector<double> playback_masses(const Cinemagraph& c) {
  return in_playback_order(c, gaussian_masses(c.scene, c.model.params.mass));
}

std::string format(const char* fmt, double a, double b = 0) {
  char buf[128];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

double frame_time(const Cinemagraph& c, int frame) { return double(frame) * c.model.params.dt; }

ModeScales mode_scales(const Cinemagraph& c, ViewMode mode) {
  ModeScales s;
  s.clusters = c.model.cluster_count();
  if (mode == ViewMode::anchored) {
    const auto mask = frozen_mask(c);
    s.masked = size_t(std::count(mask.begin(), mask.end(), uint8_t(1)));
  }
  if (mode == ViewMode::mass) {
    const auto m = gaussian_masses(c.scene, c.model.params.mass);
    if (!m.empty()) s.mass_lo = *std::min_element(m.begin(), m.end()), s.mass_hi = *std::max_element(m.begin(), m.end());
  }
  const int frames = std::max(1, c.loop.frames);
  if (mode == ViewMode::motion && !c.loop.poses.empty()) {
    // Eight frames spread over the loop: the largest motion of any, so the ramp holds still.
    SplatScene posed = c.playback;
    for (int i = 0; i < 8; ++i) {
      pose_frame(c, i * frames / 8 + frames / 16, posed);
      for (double d : displacements(c.playback, posed)) s.motion = std::max(s.motion, d);
    }
  }
  if (mode == ViewMode::force)
    for (int i = 0; i < 4; ++i)
      for (double f : field_magnitudes(c.playback, c.model.fields, frame_time(c, i * frames / 4)))
        s.force = std::max(s.force, f);
  return s;
}

std::vector<float> mode_colours(const Cinemagraph& c, ViewMode mode, const SplatScene& posed, int frame,
                                const ModeScales& scales) {
  switch (mode) {
    case ViewMode::colour: return {};
    case ViewMode::clusters: return cluster_colours(c.order.cluster_of);
    case ViewMode::anchored: return mask_colours(c.playback, frozen_mask(c));
    case ViewMode::mass: return mass_colours(playback_masses(c));
    case ViewMode::motion:
      return motion_colours(c.playback, posed, scales.motion > 0 ? scales.motion : 1e-9);
    case ViewMode::force:
      return field_colours(posed, c.model.fields, frame_time(c, frame), scales.force > 0 ? scales.force : 1e-30);
    case ViewMode::glyphs: return mask_colours(c.playback, std::vector<uint8_t>(c.playback.size(), 0));
  }
  return {};
}

std::vector<FieldGlyph> mode_glyphs(const Cinemagraph& c, int frame, int only, int cells) {
  FieldSet fields;
  if (only >= 0 && size_t(only) < c.model.fields.fields.size()) fields.fields = {c.model.fields.fields[size_t(only)]};
  else fields = c.model.fields;
  return field_glyphs(fields, c.playback.bounds(), cells, frame_time(c, frame));
}

std::vector<LegendLine> mode_legend(ViewMode mode, const ModeScales& s) {
  const Eigen::Vector3f lo = heat_colour(0), hi = heat_colour(1);
  switch (mode) {
    case ViewMode::colour: return {};
    case ViewMode::clusters:
      return {{format("%.0f SuperGaussian clusters, a colour each", double(s.clusters)), cluster_colour(0), cluster_colour(1)}};
    case ViewMode::anchored:
      return {{format("anchored / frozen (%.0f Gaussians)", double(s.masked)), kMaskHighlight, kMaskHighlight},
              {"free to move", Eigen::Vector3f(0.3f, 0.3f, 0.3f), Eigen::Vector3f(0.3f, 0.3f, 0.3f)}};
    case ViewMode::mass: return {{format("mass, log scale: %.2g .. %.2g", s.mass_lo, s.mass_hi), lo, hi, true}};
    case ViewMode::force: return {{format("|force|: 0 .. %.3g", s.force), lo, hi, true}};
    case ViewMode::motion: return {{format("motion: 0 .. %.3g scene units", s.motion), lo, hi, true}};
    case ViewMode::glyphs:
      return {{"force arrows on a grid (selected field, else all)", lo, hi, true}};
  }
  return {};
}

const SplatScene& ModePicture::of(const Cinemagraph& c, uint64_t loop, ViewMode mode, const SplatScene& posed,
                                  int frame) {
  if (mode == ViewMode::colour) return posed;
  const bool per_frame = mode == ViewMode::motion || mode == ViewMode::force;
  if (loop_ != loop || mode_ != mode) {
    loop_ = loop, mode_ = mode;
    scales_ = mode_scales(c, mode);
    still_ = per_frame ? std::vector<float>{} : mode_colours(c, mode, posed, frame, scales_);
  }
  shown_ = recoloured(posed, per_frame ? mode_colours(c, mode, posed, frame, scales_) : still_);
  return shown_;
}

}  // namespace cine::ui

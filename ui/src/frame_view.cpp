#include "cine/ui/frame_view.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>

namespace cine::ui {

FrameView::~FrameView() {
  if (texture_) glDeleteTextures(1, &texture_);
}

void FrameView::render(const SplatScene& scene, const Camera& camera, const Eigen::Vector3f& background) {
  const auto t0 = std::chrono::steady_clock::now();
  RenderOptions options;
  options.background = background;
  options.normalize_depth = true;
  const RenderResult r = render_cpu(scene, camera, options, workspace_);
  width_ = camera.width, height_ = camera.height;
  rgba_.resize(size_t(width_) * height_ * 4);
  const float* c = r.color.pixels.data();
  for (size_t i = 0, n = size_t(width_) * height_; i < n; ++i) {
    for (int k = 0; k < 3; ++k) rgba_[4 * i + k] = uint8_t(std::clamp(c[3 * i + k], 0.f, 1.f) * 255.f + 0.5f);
    rgba_[4 * i + 3] = 255;
  }
  depth_.resize(size_t(width_) * height_);
  for (size_t i = 0, n = depth_.size(); i < n; ++i) depth_[i] = r.alpha.pixels[i] >= 0.5f ? r.depth.pixels[i] : -1.f;
  upload();
  last_ms_ = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

void FrameView::use_view(uint64_t view, int frames) {
  if (view == view_ && int(kept_.size()) == frames) return;
  view_ = view;
  kept_.assign(size_t(std::max(frames, 0)), {});
  kept_depth_.assign(kept_.size(), {});
}

std::optional<float> FrameView::depth_at(int px, int py) const {
  if (px < 0 || py < 0 || px >= width_ || py >= height_ || depth_.size() != size_t(width_) * height_) return std::nullopt;
  const float z = depth_[size_t(py) * width_ + px];
  if (z <= 0) return std::nullopt;
  return z;
}

bool FrameView::show_kept(int frame) {
  if (frame < 0 || frame >= int(kept_.size()) || kept_[size_t(frame)].empty()) return false;
  rgba_ = kept_[size_t(frame)];
  depth_ = kept_depth_[size_t(frame)];
  upload();
  return true;
}

void FrameView::keep(int frame) {
  if (frame >= 0 && frame < int(kept_.size())) kept_[size_t(frame)] = rgba_, kept_depth_[size_t(frame)] = depth_;
}

void FrameView::upload() {
  if (!texture_ || tex_w_ != width_ || tex_h_ != height_) {
    if (texture_) glDeleteTextures(1, &texture_);
    glCreateTextures(GL_TEXTURE_2D, 1, &texture_);
    glTextureStorage2D(texture_, 1, GL_RGBA8, width_, height_);
    glTextureParameteri(texture_, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTextureParameteri(texture_, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    tex_w_ = width_, tex_h_ = height_;
  }
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(texture_, 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba_.data());
}

}  // namespace cine::ui

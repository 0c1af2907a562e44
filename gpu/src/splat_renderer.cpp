#include "cine/gpu/splat_renderer.h"

#include <glad/gl.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cine/gpu/gl_program.h"
#include "cine/gpu/radix_sort.h"

namespace cine::gpu {
namespace {

// Buffer bindings shared with the shaders (shaders/splat_project.comp, splat.vert, radix_*.comp).
enum Binding : GLuint {
  kPositions = 0, kRotations = 1, kLogScales = 2, kOpacity = 3, kShR = 4, kProjected = 5,
  kKeys = 6, kValues = 7, kDrawCommand = 8, kShG = 9, kShB = 10,
};
constexpr int kProjectedBytes = 48;     // struct Projected in the shaders

struct Buffer {
  GLuint name = 0;
  size_t bytes = 0;
  // (Re)allocates for at least `bytes` (never 0: GL dislikes empty SSBOs).
  void reserve(size_t need) {
    need = std::max<size_t>(need, 16);
    if (name && bytes >= need) return;
    if (name) glDeleteBuffers(1, &name);
    glCreateBuffers(1, &name);
    glNamedBufferStorage(name, GLsizeiptr(need), nullptr, GL_DYNAMIC_STORAGE_BIT);
    bytes = need;
  }
  void release() {
    if (name) glDeleteBuffers(1, &name);
    name = 0;
    bytes = 0;
  }
};

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

bool same_camera(const Camera& a, const Camera& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy && a.cx == b.cx &&
         a.cy == b.cy && a.R == b.R && a.t == b.t;
}

}  // namespace

struct SplatRenderer::Impl {
  GLuint project = 0, resolve = 0, raster = 0;
  std::unique_ptr<RadixSort> sorter;
  GLuint vao = 0, fbo = 0, accum_tex = 0, out_tex = 0;
  int width = 0, height = 0;
  bool half_float = false;
  Buffer positions, rotations, log_scales, opacity, sh_r, sh_g, sh_b;
  Buffer projected, keys, values, command;
  size_t n = 0;
  int sh_degree = 0;
  size_t max_buffer_bytes = 0;  // set_max_buffer_bytes: 0 = the driver's limit only
  bool splats_moved = true;
  bool have_camera = false;
  Camera last_camera;
  RenderStats stats;

  ~Impl() {
    for (GLuint p : {project, resolve, raster})
      if (p) glDeleteProgram(p);
    for (Buffer* b : {&positions, &rotations, &log_scales, &opacity, &sh_r, &sh_g, &sh_b, &projected, &keys,
                      &values, &command})
      b->release();
    if (vao) glDeleteVertexArrays(1, &vao);
    release_targets();
  }

  void release_targets() {
    if (fbo) glDeleteFramebuffers(1, &fbo);
    if (accum_tex) glDeleteTextures(1, &accum_tex);
    if (out_tex) glDeleteTextures(1, &out_tex);
    fbo = accum_tex = out_tex = 0;
  }

  Status ensure_targets(int w, int h, bool half) {
    if (fbo && w == width && h == height && half == half_float) return ok_status();
    GLint max_size = 0;
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (w < 1 || h < 1 || w > max_size || h > max_size)
      return fail("render size ", w, "x", h, " out of range (1..", max_size, ")");
    release_targets();
    glCreateTextures(GL_TEXTURE_2D, 1, &accum_tex);
    glTextureStorage2D(accum_tex, 1, half ? GL_RGBA16F : GL_RGBA32F, w, h);
    glTextureParameteri(accum_tex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(accum_tex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateTextures(GL_TEXTURE_2D, 1, &out_tex);
    glTextureStorage2D(out_tex, 1, GL_RGBA32F, w, h);
    glTextureParameteri(out_tex, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTextureParameteri(out_tex, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glCreateFramebuffers(1, &fbo);
    glNamedFramebufferTexture(fbo, GL_COLOR_ATTACHMENT0, accum_tex, 0);
    if (glCheckNamedFramebufferStatus(fbo, GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
      return fail("the ", half ? "RGBA16F" : "RGBA32F", " offscreen framebuffer is not supported by this driver");
    width = w;
    height = h;
    half_float = half;
    return ok_status();
  }

  void run_projection(const Camera& cam) {
    // Instanced strip quads, and the expanded form; the shader counts the visible splats into both.
    const GLuint draw[8] = {4, 0, 0, 0, 0, 1, 0, 0};
    glNamedBufferSubData(command.name, 0, sizeof draw, draw);
    glUseProgram(project);
    glUniform1ui(glGetUniformLocation(project, "count"), GLuint(n));
    glUniformMatrix3fv(glGetUniformLocation(project, "view_rotation"), 1, GL_FALSE, cam.R.data());
    glUniform3fv(glGetUniformLocation(project, "view_translation"), 1, cam.t.data());
    const Eigen::Vector3f c = cam.center();
    glUniform3fv(glGetUniformLocation(project, "camera_center"), 1, c.data());
    glUniform4f(glGetUniformLocation(project, "intrinsics"), cam.fx, cam.fy, cam.cx, cam.cy);
    glUniform2f(glGetUniformLocation(project, "tan_fov"), 0.5f * float(cam.width) / cam.fx,
                0.5f * float(cam.height) / cam.fy);
    glUniform2f(glGetUniformLocation(project, "image_size"), float(cam.width), float(cam.height));
    glUniform1i(glGetUniformLocation(project, "sh_degree"), sh_degree);
    glUniform1i(glGetUniformLocation(project, "sh_per_channel"), sh_coeff_count(sh_degree));
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kPositions, positions.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kRotations, rotations.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kLogScales, log_scales.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kOpacity, opacity.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kShR, sh_r.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kShG, sh_g.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kShB, sh_b.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kProjected, projected.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kKeys, keys.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kValues, values.name);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kDrawCommand, command.name);
    glDispatchCompute(GLuint((n + 255) / 256), 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT | GL_COMMAND_BARRIER_BIT);
    ++stats.projections;
  }

  void run_sort() {
    sorter->sort(keys.name, values.name, GLuint(n));
    ++stats.sorts;
  }

  void run_raster(const RenderSettings& s) {
    glBindFramebuffer(GL_FRAMEBUFFER, fbo);
    glViewport(0, 0, width, height);
    const float zero[4] = {0, 0, 0, 0};
    glClearNamedFramebufferfv(fbo, GL_COLOR, 0, zero);
    if (n > 0) {
      glDisable(GL_DEPTH_TEST);
      glDisable(GL_CULL_FACE);
      glEnable(GL_BLEND);
      // Front to back "under": dst += (1 - dst.a) * src, for colour and alpha alike.
      glBlendFuncSeparate(GL_ONE_MINUS_DST_ALPHA, GL_ONE, GL_ONE_MINUS_DST_ALPHA, GL_ONE);
      glBlendEquation(GL_FUNC_ADD);
      glUseProgram(raster);
      glUniform2f(glGetUniformLocation(raster, "image_size"), float(width), float(height));
      glUniform1i(glGetUniformLocation(raster, "footprint_tiles"), s.footprint == Footprint::tiles ? 1 : 0);
      const bool expanded = s.quads == QuadDraw::expanded;
      glUniform1i(glGetUniformLocation(raster, "expanded"), expanded ? 1 : 0);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kProjected, projected.name);
      glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kValues, values.name);
      glBindVertexArray(vao);
      glBindBuffer(GL_DRAW_INDIRECT_BUFFER, command.name);
      if (expanded)
        glDrawArraysIndirect(GL_TRIANGLES, reinterpret_cast<const void*>(uintptr_t(16)));
      else
        glDrawArraysIndirect(GL_TRIANGLE_STRIP, nullptr);
      glBindBuffer(GL_DRAW_INDIRECT_BUFFER, 0);
      glDisable(GL_BLEND);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glMemoryBarrier(GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
    glUseProgram(resolve);
    glUniform3fv(glGetUniformLocation(resolve, "background"), 1, s.background.data());
    glBindTextureUnit(0, accum_tex);
    glBindImageTexture(1, out_tex, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_RGBA32F);
    glDispatchCompute(GLuint((width + 15) / 16), GLuint((height + 15) / 16), 1);
    glMemoryBarrier(GL_TEXTURE_UPDATE_BARRIER_BIT | GL_TEXTURE_FETCH_BARRIER_BIT | GL_FRAMEBUFFER_BARRIER_BIT);
  }
};

SplatRenderer::SplatRenderer() : d_(std::make_unique<Impl>()) {}
SplatRenderer::~SplatRenderer() = default;

Result<std::unique_ptr<SplatRenderer>> SplatRenderer::create() {
  if (!glDispatchCompute) return fail("splat renderer: no current OpenGL 4.5 context (create one first)");
  std::unique_ptr<SplatRenderer> r(new SplatRenderer());
  Impl& d = *r->d_;
  struct Compute {
    GLuint* out;
    const char* file;
  };
  for (const Compute& c : {Compute{&d.project, "splat_project.comp"}, Compute{&d.resolve, "splat_resolve.comp"}}) {
    auto p = compile_compute_program(c.file);
    if (!p) return fail("splat renderer: ", p.message());
    *c.out = *p;
  }
  auto raster = compile_render_program("splat.vert", "splat.frag");
  if (!raster) return fail("splat renderer: ", raster.message());
  d.raster = *raster;
  auto sorter = RadixSort::create();
  if (!sorter) return fail("splat renderer: ", sorter.message());
  d.sorter = std::move(*sorter);
  glCreateVertexArrays(1, &d.vao);
  d.command.reserve(32);
  return r;
}

void SplatRenderer::set_max_buffer_bytes(size_t bytes) { d_->max_buffer_bytes = bytes; }

Status SplatRenderer::set_scene(const SplatScene& scene) {
  if (!scene.consistent()) return fail("splat renderer: scene arrays do not match its size and SH degree");
  Impl& d = *d_;
  const size_t n = scene.size();
  const int k = scene.sh_per_channel();
  GLint64 max_block = 0;
  glGetInteger64v(GL_MAX_SHADER_STORAGE_BLOCK_SIZE, &max_block);
  size_t limit = size_t(std::max<GLint64>(max_block, 0));
  const char* limit_name = "this driver's GL_MAX_SHADER_STORAGE_BLOCK_SIZE";
  if (d.max_buffer_bytes && d.max_buffer_bytes < limit) {
    limit = d.max_buffer_bytes;
    limit_name = "the renderer's buffer cap";
  }
  const size_t largest = std::max(n * size_t(k) * 4, n * size_t(kProjectedBytes));
  auto mib = [](size_t b) { return std::to_string((b + (1 << 20) - 1) >> 20) + " MiB"; };
  if (largest > limit)
    return fail("splat renderer: ", n, " splats at SH degree ", scene.sh_degree, " need a ", mib(largest),
                " buffer, over ", limit_name, " of ", mib(limit), " (at most ", limit / std::max<size_t>(size_t(k) * 4, kProjectedBytes),
                " splats at this degree); render on the CPU (--renderer cpu) or use fewer splats");
  if (n > size_t(UINT32_MAX / 2)) return fail("splat renderer: too many splats (", n, ")");
  while (glGetError() != GL_NO_ERROR) {
  }
  d.n = n;
  d.sh_degree = scene.sh_degree;
  d.positions.reserve(n * 12);
  d.rotations.reserve(n * 16);
  d.log_scales.reserve(n * 12);
  d.opacity.reserve(n * 4);
  for (Buffer* b : {&d.sh_r, &d.sh_g, &d.sh_b}) b->reserve(n * size_t(k) * 4);
  d.projected.reserve(n * kProjectedBytes);
  d.keys.reserve(n * 4);
  d.values.reserve(n * 4);
  if (glGetError() == GL_OUT_OF_MEMORY) {
    for (Buffer* b : {&d.positions, &d.rotations, &d.log_scales, &d.opacity, &d.sh_r, &d.sh_g, &d.sh_b, &d.projected,
                      &d.keys, &d.values})
      b->release();
    d.n = 0;
    return fail("splat renderer: the GPU ran out of memory allocating buffers for ", n, " splats at SH degree ",
                scene.sh_degree, " (", mib(n * (size_t(k) * 12 + 16 + 28 + kProjectedBytes + 8)), ")");
  }
  size_t bytes = 0;
  auto upload = [&bytes](Buffer& b, const void* data, size_t size) {
    if (size) glNamedBufferSubData(b.name, 0, GLsizeiptr(size), data);
    bytes += size;
  };
  upload(d.log_scales, scene.log_scales.data(), n * 12);
  upload(d.opacity, scene.opacity_logits.data(), n * 4);
  // Channel-major per Gaussian in the scene -> one (n x K) array per channel on the GPU, regrouped
  // 64k Gaussians at a time (a whole channel's copy would add 4·K·n bytes to the peak).
  constexpr size_t kPiece = 65536;
  std::vector<float> channel(std::min(n, kPiece) * size_t(k));
  Buffer* sh_buffers[3] = {&d.sh_r, &d.sh_g, &d.sh_b};
  for (int c = 0; c < 3; ++c) {
    for (size_t first = 0; first < n; first += kPiece) {
      const size_t m = std::min(kPiece, n - first);
      for (size_t j = 0; j < m; ++j)
        std::copy_n(&scene.sh[((first + j) * 3 + size_t(c)) * size_t(k)], k, &channel[j * size_t(k)]);
      glNamedBufferSubData(sh_buffers[c]->name, GLintptr(first * size_t(k) * 4), GLsizeiptr(m * size_t(k) * 4),
                           channel.data());
    }
    bytes += n * size_t(k) * 4;
  }
  d.stats.static_upload_bytes = bytes;
  return update_dynamic(scene.positions, scene.rotations);
}

Status SplatRenderer::update_dynamic(std::span<const float> positions, std::span<const float> rotations) {
  Impl& d = *d_;
  if (positions.size() != d.n * 3 || rotations.size() != d.n * 4)
    return fail("splat renderer: update_dynamic got ", positions.size(), " position and ", rotations.size(),
                " rotation floats, expected ", d.n * 3, " and ", d.n * 4, " for ", d.n, " splats");
  if (d.n) {
    glNamedBufferSubData(d.positions.name, 0, GLsizeiptr(positions.size_bytes()), positions.data());
    glNamedBufferSubData(d.rotations.name, 0, GLsizeiptr(rotations.size_bytes()), rotations.data());
  }
  d.stats.dynamic_upload_bytes = positions.size_bytes() + rotations.size_bytes();
  d.splats_moved = true;
  return ok_status();
}

Status SplatRenderer::render(const Camera& camera, const RenderSettings& settings) {
  Impl& d = *d_;
  if (!(camera.fx > 0 && camera.fy > 0)) return fail("splat renderer: camera focal lengths must be positive");
  Status t = d.ensure_targets(camera.width, camera.height, settings.half_float);
  if (!t) return fail("splat renderer: ", t.message());
  const bool moved = d.splats_moved || !d.have_camera || !same_camera(camera, d.last_camera);
  d.stats.project_ms = d.stats.sort_ms = d.stats.raster_ms = 0;
  auto t0 = Clock::now();
  if (settings.measure_timings) glFinish();
  if (moved && d.n > 0) {
    t0 = Clock::now();
    d.run_projection(camera);
    if (settings.measure_timings) {
      glFinish();
      d.stats.project_ms = ms_since(t0);
      t0 = Clock::now();
    }
    d.run_sort();
    if (settings.measure_timings) {
      glFinish();
      d.stats.sort_ms = ms_since(t0);
    }
  }
  d.splats_moved = false;
  d.have_camera = true;
  d.last_camera = camera;
  t0 = Clock::now();
  d.run_raster(settings);
  if (settings.measure_timings) {
    glFinish();
    d.stats.raster_ms = ms_since(t0);
    GLuint cmd[4] = {0, 0, 0, 0};
    glGetNamedBufferSubData(d.command.name, 0, sizeof cmd, cmd);
    d.stats.visible = d.n ? cmd[1] : 0;
  }
  ++d.stats.frames;
  return ok_status();
}

Image SplatRenderer::read_image(int channels) const {
  const Impl& d = *d_;
  Image rgba(d.width, d.height, 4);
  if (!d.out_tex) return Image();
  glGetTextureImage(d.out_tex, 0, GL_RGBA, GL_FLOAT, GLsizei(rgba.pixels.size() * 4), rgba.pixels.data());
  if (channels == 4) return rgba;
  Image out(d.width, d.height, channels);
  const size_t n = size_t(d.width) * d.height;
  for (size_t i = 0; i < n; ++i)
    for (int c = 0; c < channels; ++c) out.pixels[i * size_t(channels) + size_t(c)] = rgba.pixels[i * 4 + size_t(c)];
  return out;
}

std::vector<uint8_t> SplatRenderer::read_rgb8() const { return to_rgb8(read_image(3)); }
std::vector<uint8_t> SplatRenderer::read_rgba8() const { return to_rgb8(read_image(4)); }

unsigned SplatRenderer::output_texture() const { return d_->out_tex; }
int SplatRenderer::width() const { return d_->width; }
int SplatRenderer::height() const { return d_->height; }
size_t SplatRenderer::splat_count() const { return d_->n; }
const RenderStats& SplatRenderer::stats() const { return d_->stats; }

}  // namespace cine::gpu

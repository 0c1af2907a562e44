// A real headless context on this machine (Mesa llvmpipe through EGL here): version >= 4.5 core and
// a compute shader that runs.
#include "cine/gpu/gl_context.h"

#include <glad/gl.h>
#include <gtest/gtest.h>

#include <bit>
#include <numeric>

#include "cine/gpu/gl_program.h"
#include "cine/render/splat_constants.h"

namespace {

TEST(GlContext, HeadlessEglGivesOpenGl45Core) {
  auto ctx = cine::gpu::create_headless_gl_context();
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  const auto& info = (*ctx)->info();
  EXPECT_TRUE(info.major > 4 || (info.major == 4 && info.minor >= 5)) << info.version;
  EXPECT_NE(info.version.find("Core"), std::string::npos) << info.version;
  EXPECT_FALSE(info.renderer.empty());
  EXPECT_EQ(info.platform.rfind("EGL", 0), 0u) << info.platform;
  GLint profile = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  std::printf("context: %s via %s, %s\n", info.version.c_str(), info.platform.c_str(), info.renderer.c_str());
}

TEST(GlContext, ComputeShaderRuns) {
  auto ctx = cine::gpu::create_headless_gl_context();
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto prog = cine::gpu::compile_compute_program("selftest_double.comp");
  ASSERT_TRUE(prog.ok()) << prog.message();
  constexpr unsigned n = 1000;
  std::vector<GLuint> in(n);
  std::iota(in.begin(), in.end(), 7u);
  GLuint buf[2];
  glCreateBuffers(2, buf);
  glNamedBufferStorage(buf[0], n * 4, in.data(), 0);
  glNamedBufferStorage(buf[1], n * 4, nullptr, GL_MAP_READ_BIT);
  glUseProgram(*prog);
  glUniform1ui(glGetUniformLocation(*prog, "count"), n);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf[0]);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 1, buf[1]);
  glDispatchCompute((n + 63) / 64, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<GLuint> out(n);
  glGetNamedBufferSubData(buf[1], 0, n * 4, out.data());
  for (unsigned i = 0; i < n; ++i) ASSERT_EQ(out[i], 2 * (i + 7)) << i;
  glDeleteBuffers(2, buf);
  glDeleteProgram(*prog);
  EXPECT_EQ(glGetError(), GLenum(GL_NO_ERROR));
}

// The shaders compute with the very bits of the C++ constants (no literal copies in GLSL).
TEST(GlContext, ShadersSeeTheSplatConstantsBitForBit) {
  auto ctx = cine::gpu::create_headless_gl_context();
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto prog = cine::gpu::compile_compute_program("selftest_constants.comp");
  ASSERT_TRUE(prog.ok()) << prog.message();
  GLuint buf = 0;
  glCreateBuffers(1, &buf);
  glNamedBufferStorage(buf, 9 * 4, nullptr, GL_MAP_READ_BIT);
  glUseProgram(*prog);
  glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, buf);
  glDispatchCompute(1, 1, 1);
  glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);
  std::vector<GLuint> out(9);
  glGetNamedBufferSubData(buf, 0, 9 * 4, out.data());
  EXPECT_EQ(out[0], GLuint(cine::kTileSize));
  const float expected[] = {cine::kNearCull,       cine::kCov2dDilation, cine::kFrustumClampFactor,
                            cine::kEigenvalueFloor, cine::kRadiusSigmas,  cine::kMaxAlpha,
                            cine::kMinAlpha,        cine::kTransmittanceStop};
  for (int i = 0; i < 8; ++i) EXPECT_EQ(out[i + 1], std::bit_cast<GLuint>(expected[i])) << "constant " << i;
  glDeleteBuffers(1, &buf);
  glDeleteProgram(*prog);
}

TEST(GlContext, ShaderErrorsNameTheFile) {
  auto ctx = cine::gpu::create_headless_gl_context();
  ASSERT_TRUE(ctx.ok()) << ctx.message();
  auto missing = cine::gpu::compile_compute_program("no_such_shader.comp");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.message().find("no_such_shader.comp"), std::string::npos);
  auto broken = cine::gpu::compile_compute_program("selftest_double.comp", "#define count this is not glsl");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.message().find("compile error"), std::string::npos) << broken.message();
}

}  // namespace

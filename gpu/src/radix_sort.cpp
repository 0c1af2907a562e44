#include "cine/gpu/radix_sort.h"

#include <glad/gl.h>


#include "cine/assert.h"
#include "cine/gpu/gl_program.h"

namespace cine::gpu {
namespace {
enum SortBinding : GLuint { kKeysIn = 0, kValuesIn = 1, kKeysOut = 2, kValuesOut = 3, kHistogram = 4 };
constexpr GLuint kBlock = 256 * 8;  // keys per work group: 256 threads x ITEMS in radix_*.comp

GLuint make_buffer(size_t bytes) {
  GLuint b = 0;
  glCreateBuffers(1, &b);
  glNamedBufferStorage(b, GLsizeiptr(std::max<size_t>(bytes, 16)), nullptr, GL_DYNAMIC_STORAGE_BIT);
  return b;
}
}  // namespace

Result<std::unique_ptr<RadixSort>> RadixSort::create() {
  std::unique_ptr<RadixSort> r(new RadixSort());
  auto h = compile_compute_program("radix_histogram.comp");
  if (!h) return h.error();
  r->histogram_ = *h;
  auto s = compile_compute_program("radix_scan.comp");
  if (!s) return s.error();
  r->scan_ = *s;
  auto x = compile_compute_program("radix_scatter.comp");
  if (!x) return x.error();
  r->scatter_ = *x;
  return r;
}

RadixSort::~RadixSort() {
  for (GLuint p : {histogram_, scan_, scatter_})
    if (p) glDeleteProgram(p);
  for (GLuint b : {scratch_keys_, scratch_values_, hist_})
    if (b) glDeleteBuffers(1, &b);
}

void RadixSort::reserve(uint32_t count) {
  if (count <= capacity_ && scratch_keys_) return;
  for (GLuint* b : {&scratch_keys_, &scratch_values_, &hist_})
    if (*b) glDeleteBuffers(1, b);
  capacity_ = std::max<uint32_t>(count, 1024);
  scratch_keys_ = make_buffer(size_t(capacity_) * 4);
  scratch_values_ = make_buffer(size_t(capacity_) * 4);
  hist_ = make_buffer(size_t(16) * 4 * ((capacity_ + kBlock - 1) / kBlock));
}

void RadixSort::sort(unsigned keys, unsigned values, uint32_t count, int key_bits) {
  CINE_ASSERT(key_bits >= 4 && key_bits <= 32 && key_bits % 4 == 0);
  if (count < 2) return;
  reserve(count);
  // An even number of passes, so the result lands back in the caller's buffers.
  int passes = key_bits / 4;
  passes += passes & 1;
  const GLuint blocks = (count + kBlock - 1) / kBlock;
  const GLuint bufs_keys[2] = {keys, scratch_keys_}, bufs_values[2] = {values, scratch_values_};
  for (int pass = 0; pass < passes; ++pass) {
    const int src = pass & 1, dst = 1 - src;
    const GLuint shift = GLuint(4 * pass);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kKeysIn, bufs_keys[src]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kValuesIn, bufs_values[src]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kKeysOut, bufs_keys[dst]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kValuesOut, bufs_values[dst]);
    glBindBufferBase(GL_SHADER_STORAGE_BUFFER, kHistogram, hist_);
    glUseProgram(histogram_);
    glUniform1ui(glGetUniformLocation(histogram_, "count"), count);
    glUniform1ui(glGetUniformLocation(histogram_, "shift"), shift);
    glUniform1ui(glGetUniformLocation(histogram_, "num_blocks"), blocks);
    glDispatchCompute(blocks, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram(scan_);
    glUniform1ui(glGetUniformLocation(scan_, "length"), 16 * blocks);
    glDispatchCompute(1, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
    glUseProgram(scatter_);
    glUniform1ui(glGetUniformLocation(scatter_, "count"), count);
    glUniform1ui(glGetUniformLocation(scatter_, "shift"), shift);
    glUniform1ui(glGetUniformLocation(scatter_, "num_blocks"), blocks);
    glDispatchCompute(blocks, 1, 1);
    glMemoryBarrier(GL_SHADER_STORAGE_BARRIER_BIT);
  }
}

void RadixSort::sort_host(std::vector<uint32_t>& keys, std::vector<uint32_t>& values) {
  CINE_ASSERT(keys.size() == values.size());
  const uint32_t n = uint32_t(keys.size());
  if (n == 0) return;
  GLuint k = make_buffer(size_t(n) * 4), v = make_buffer(size_t(n) * 4);
  glNamedBufferSubData(k, 0, GLsizeiptr(n) * 4, keys.data());
  glNamedBufferSubData(v, 0, GLsizeiptr(n) * 4, values.data());
  sort(k, v, n);
  glGetNamedBufferSubData(k, 0, GLsizeiptr(n) * 4, keys.data());
  glGetNamedBufferSubData(v, 0, GLsizeiptr(n) * 4, values.data());
  glDeleteBuffers(1, &k);
  glDeleteBuffers(1, &v);
}

}  // namespace cine::gpu

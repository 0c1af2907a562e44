#include "cine/project/trajectory_file.h"

#include <cstring>
#include <fstream>

#include "cine/atomic_file.h"

namespace cine {
namespace {

constexpr char kMagic[8] = {'C', 'I', 'N', 'E', 'T', 'R', 'A', 'J'};
constexpr uint32_t kVersion = 1;
constexpr uint32_t kRotationsPresent = 1;
constexpr uint64_t kHeaderBytes = 40;

template <class T>
void put(std::ostream& os, T v) {
  os.write(reinterpret_cast<const char*>(&v), sizeof v);
}

template <class T>
T get(const char* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

void put_floats(std::ostream& os, const std::vector<float>& v) {
  os.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(float)));
}

}  // namespace

Status write_trajectory(const std::filesystem::path& path, const TrajectoryHeader& h,
                        const TrajectoryFrameSource& frame_source, const std::function<void(int, int)>& progress,
                        const std::atomic<bool>* cancel) {
  return write_file_atomic(path, [&](std::ostream& os) -> Status {
    os.write(kMagic, sizeof kMagic);
    put<uint32_t>(os, kVersion);
    put<uint32_t>(os, kRotationsPresent);
    put<uint64_t>(os, h.gaussians);
    put<uint32_t>(os, h.frames);
    put<float>(os, h.fps);
    put<float>(os, h.dt);
    put<uint32_t>(os, 0);  // reserved
    std::vector<float> positions(3 * h.gaussians), rotations(4 * h.gaussians);
    for (uint32_t f = 0; f < h.frames; ++f) {
      if (cancel && cancel->load()) return fail(path.string(), ": cancelled at frame ", f, " of ", h.frames);
      frame_source(f, positions, rotations);
      if (positions.size() != 3 * h.gaussians || rotations.size() != 4 * h.gaussians)
        return fail(path.string(), ": frame ", f, ": the frame source gave the wrong number of values");
      put_floats(os, positions);
      put_floats(os, rotations);
      if (progress) progress(int(f) + 1, int(h.frames));
    }
    return ok_status();
  });
}

Result<Trajectory> read_trajectory(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (ec) return fail(name, ": cannot read the trajectory file: ", ec.message());
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(name, ": cannot open the trajectory file");
  char head[kHeaderBytes];
  if (size < kHeaderBytes || !in.read(head, kHeaderBytes))
    return fail(name, ": ", size, " bytes is shorter than the 40-byte CINETRAJ header");
  if (std::memcmp(head, kMagic, sizeof kMagic) != 0) return fail(name, ": byte 0: expected the magic \"CINETRAJ\"");
  if (const auto v = get<uint32_t>(head + 8); v != kVersion)
    return fail(name, ": byte 8: expected version 1, found ", v);
  if (const auto flags = get<uint32_t>(head + 12); flags != kRotationsPresent)
    return fail(name, ": byte 12: expected flags 1 (rotations present), found ", flags);
  Trajectory t;
  t.header.gaussians = get<uint64_t>(head + 16);
  t.header.frames = get<uint32_t>(head + 24);
  t.header.fps = get<float>(head + 28);
  t.header.dt = get<float>(head + 32);
  // The body the header implies, computed without overflow, must be exactly what the file holds.
  const uint64_t n = t.header.gaussians, F = t.header.frames, body = size - kHeaderBytes;
  const uint64_t frame_bytes = 28;  // per Gaussian: 3 + 4 floats
  if (n > body / frame_bytes || (F > 0 && n * frame_bytes > body / F) || n * frame_bytes * F != body)
    return fail(name, ": the header's ", n, " Gaussians x ", F, " frames need ", "28 x n x F bytes after the header, the file has ",
                body);
  // With no Gaussians every frame is zero bytes, so the size check above cannot bound F: a 40-byte
  // file could make us allocate F empty frames (found by tests/fuzz, fuzz_trajectory).
  if (n == 0 && F > 0)
    return fail(name, ": byte 16: the header declares 0 Gaussians in ", F, " frames; a trajectory moves at least one");
  t.positions.resize(F);
  t.rotations.resize(F);
  for (uint64_t f = 0; f < F; ++f) {
    t.positions[f].resize(3 * n);
    t.rotations[f].resize(4 * n);
    in.read(reinterpret_cast<char*>(t.positions[f].data()), std::streamsize(3 * n * sizeof(float)));
    in.read(reinterpret_cast<char*>(t.rotations[f].data()), std::streamsize(4 * n * sizeof(float)));
    if (!in) return fail(name, ": frame ", f, ": the file ended early");
  }
  return t;
}

}  // namespace cine

#include "fuzz_targets.h"

#include <cstring>
#include <string_view>

#include <zlib.h>

#include "cine/dataset/colmap.h"
#include "cine/dataset/dataset.h"
#include "cine/image.h"
#include "cine/io/dot_splat.h"
#include "cine/io/ksplat.h"
#include "cine/io/ply.h"
#include "cine/io/spz.h"
#include "cine/project/project.h"
#include "cine/project/trajectory_file.h"
#include "fuzz_input.h"

namespace cine::fuzz {
namespace {

std::string_view bytes(const uint8_t* data, size_t size) { return {reinterpret_cast<const char*>(data), size}; }

// Writes a COLMAP model's three files from one input and reads the model.
int colmap(const uint8_t* data, size_t size, const std::string& ext) {
  const auto parts = split(data, size, 3);
  write_file("cameras" + ext, parts[0]);
  write_file("images" + ext, parts[1]);
  write_file("points3D" + ext, parts[2]);
  auto model = read_colmap_model(scratch());
  if (model)
    for (const ColmapImage& im : model->images)
      if (im.points2d.size() != im.point3d_ids.size()) __builtin_trap();
  return 0;
}

std::string gzip(std::string_view raw) {
  z_stream zs{};
  if (deflateInit2(&zs, 1, Z_DEFLATED, 16 + MAX_WBITS, 8, Z_DEFAULT_STRATEGY) != Z_OK) __builtin_trap();
  std::string out(deflateBound(&zs, uLong(raw.size())) + 64, '\0');
  zs.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(raw.data()));
  zs.avail_in = uInt(raw.size());
  zs.next_out = reinterpret_cast<Bytef*>(out.data());
  zs.avail_out = uInt(out.size());
  if (deflate(&zs, Z_FINISH) != Z_STREAM_END) __builtin_trap();
  out.resize(zs.total_out);
  deflateEnd(&zs);
  return out;
}

}  // namespace

int ply(const uint8_t* data, size_t size) {
  PlyReadInfo info;
  auto scene = read_splat_ply(write_file("in.ply", bytes(data, size)), &info);
  if (scene && !scene->consistent()) __builtin_trap();  // a scene that is read must be whole
  return 0;
}

int splat(const uint8_t* data, size_t size) {
  auto scene = read_dot_splat(write_file("in.splat", bytes(data, size)));
  if (scene && !scene->consistent()) __builtin_trap();
  return 0;
}

int spz(const uint8_t* data, size_t size) {
  // A gzip file or a version 4 file ("NGSP", version 4: zstd streams behind a plain header) goes in
  // as it is; anything else is the inflated stream, gzipped here, so mutations reach the .spz
  // decoder itself and not only zlib's checks of the compressed bytes.
  const bool gzipped = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  const bool v4 = size >= 8 && std::memcmp(data, "NGSP\x04\0\0\0", 8) == 0;
  auto scene = read_spz(write_file("in.spz", gzipped || v4 ? std::string(bytes(data, size)) : gzip(bytes(data, size))));
  if (scene && !scene->consistent()) __builtin_trap();
  return 0;
}

int ksplat(const uint8_t* data, size_t size) {
  auto scene = read_ksplat(write_file("in.ksplat", bytes(data, size)));
  if (scene && !scene->consistent()) __builtin_trap();
  return 0;
}

int colmap_bin(const uint8_t* data, size_t size) {
  // The text files of an earlier run would be read if cameras.bin were absent; it never is here.
  return colmap(data, size, ".bin");
}

int colmap_txt(const uint8_t* data, size_t size) {
  std::error_code ec;
  std::filesystem::remove(scratch() / "cameras.bin", ec);  // else the binary model is read
  return colmap(data, size, ".txt");
}

int transforms(const uint8_t* data, size_t size) {
  // The images it names are absent (or are other scratch files), so frames end as missing images
  // after their poses are read.
  const auto path = write_file("transforms.json", bytes(data, size));
  (void)load_dataset(path);
  (void)transforms_frame_camera(path, 0);
  return 0;
}

int project(const uint8_t* data, size_t size) {
  auto p = read_project(write_file("in.cine.json", bytes(data, size)));
  if (!p) return 0;
  const auto again = scratch() / "again.cine.json";  // what we write we must read back
  if (!write_project(again, *p)) __builtin_trap();
  if (!read_project(again)) __builtin_trap();
  return 0;
}

int trajectory(const uint8_t* data, size_t size) {
  auto t = read_trajectory(write_file("in.traj", bytes(data, size)));
  if (!t) return 0;
  if (t->positions.size() != t->header.frames || t->rotations.size() != t->header.frames) __builtin_trap();
  for (uint32_t f = 0; f < t->header.frames; ++f)
    if (t->positions[f].size() != 3 * t->header.gaussians || t->rotations[f].size() != 4 * t->header.gaussians)
      __builtin_trap();
  return 0;
}

int image(const uint8_t* data, size_t size) {
  auto im = read_image(write_file("in.img", bytes(data, size)));
  if (im && im->pixels.size() != size_t(im->width) * size_t(im->height) * size_t(im->channels)) __builtin_trap();
  return 0;
}

const std::vector<NamedTarget>& targets() {
  static const std::vector<NamedTarget> all = {
      {"ply", ply},         {"splat", splat},     {"spz", spz},     {"ksplat", ksplat}, {"colmap_bin", colmap_bin}, {"colmap_txt", colmap_txt},
      {"transforms", transforms}, {"project", project}, {"trajectory", trajectory}, {"image", image}};
  return all;
}

}  // namespace cine::fuzz

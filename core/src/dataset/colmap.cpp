#include "cine/dataset/colmap.h"

#include <bit>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace cine {
namespace {

namespace fs = std::filesystem;

struct ModelInfo {
  const char* name;
  int params;
};
// COLMAP's camera model ids (src/colmap/sensor/models.h).
constexpr ModelInfo kModels[] = {
    {"SIMPLE_PINHOLE", 3}, {"PINHOLE", 4}, {"SIMPLE_RADIAL", 4}, {"RADIAL", 5}, {"OPENCV", 8},
    {"OPENCV_FISHEYE", 8}, {"FULL_OPENCV", 12}, {"FOV", 5}, {"SIMPLE_RADIAL_FISHEYE", 4},
    {"RADIAL_FISHEYE", 5}, {"THIN_PRISM_FISHEYE", 12}, {"RAD_TAN_THIN_PRISM_FISHEYE", 16}};
constexpr int kModelCount = int(sizeof(kModels) / sizeof(kModels[0]));

int params_of_model(const std::string& name) {
  for (const auto& m : kModels)
    if (name == m.name) return m.params;
  return -1;
}

Result<std::string> read_whole(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string(), ": cannot open file");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Little-endian reads from a byte buffer with bounds checks that name the offset.
class Bytes {
 public:
  Bytes(std::string file, std::string data) : file_(std::move(file)), data_(std::move(data)) {}
  size_t offset() const { return pos_; }
  size_t left() const { return data_.size() - pos_; }
  template <class T>
  bool get(T& v) {
    static_assert(std::endian::native == std::endian::little, "COLMAP reader assumes a little-endian host");
    if (left() < sizeof(T)) return false;
    std::memcpy(&v, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  bool get_string(std::string& s) {  // NUL-terminated
    const size_t end = data_.find('\0', pos_);
    if (end == std::string::npos) return false;
    s.assign(data_, pos_, end - pos_);
    pos_ = end + 1;
    return true;
  }
  Error truncated(const std::string& what) const {
    return fail(file_, ": byte ", data_.size(), ": file is truncated (expected ", what, " at byte ", pos_, ")");
  }
  // An error unless `count` items of at least `min_bytes` each can still follow.
  bool fits(uint64_t count, uint64_t min_bytes) const { return min_bytes == 0 || count <= left() / min_bytes; }
  Error too_many(uint64_t count, const std::string& what) const {
    return fail(file_, ": byte ", pos_, ": ", count, " ", what, " are declared but the file ends at byte ",
                data_.size(), ", ", left(), " bytes later (truncated or corrupt file)");
  }
  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::string data_;
  size_t pos_ = 0;
};

// A binary model file opened after its leading uint64 count of records, checked against the bytes
// left (each record is at least min_bytes long); `record` names one in messages ("camera").
struct CountedFile {
  Bytes bytes;
  uint64_t count = 0;
};

Result<CountedFile> open_counted(const fs::path& path, const std::string& record, uint64_t min_bytes) {
  auto data = read_whole(path);
  if (!data) return data.error();
  CountedFile f{Bytes(path.string(), std::move(*data))};
  if (!f.bytes.get(f.count)) return f.bytes.truncated("the " + record + " count");
  if (!f.bytes.fits(f.count, min_bytes)) return f.bytes.too_many(f.count, record + "s");
  return f;
}

Status read_cameras_bin(const fs::path& path, ColmapModel& m) {
  auto file = open_counted(path, "camera", 24);
  if (!file) return file.error();
  Bytes& b = file->bytes;
  const uint64_t n = file->count;
  for (uint64_t i = 0; i < n; ++i) {
    ColmapCamera c;
    int32_t model_id = 0;
    uint64_t w = 0, h = 0;
    if (!b.get(c.id) || !b.get(model_id) || !b.get(w) || !b.get(h)) return b.truncated("camera " + std::to_string(i));
    if (model_id < 0 || model_id >= kModelCount)
      return fail(b.file(), ": byte ", b.offset() - 20, ": camera ", c.id, " has unknown model id ", model_id);
    if (w == 0 || h == 0 || w > 1000000 || h > 1000000)
      return fail(b.file(), ": camera ", c.id, " has an implausible size ", w, "x", h);
    c.model = kModels[model_id].name;
    c.width = int(w);
    c.height = int(h);
    c.params.resize(size_t(kModels[model_id].params));
    for (double& p : c.params)
      if (!b.get(p)) return b.truncated("the parameters of camera " + std::to_string(c.id));
    m.cameras.push_back(std::move(c));
  }
  return ok_status();
}

Status read_images_bin(const fs::path& path, ColmapModel& m) {
  auto file = open_counted(path, "image", 4 + 56 + 4 + 1 + 8);
  if (!file) return file.error();
  Bytes& b = file->bytes;
  const uint64_t n = file->count;
  for (uint64_t i = 0; i < n; ++i) {
    ColmapImage im;
    if (!b.get(im.id)) return b.truncated("image " + std::to_string(i));
    for (int k = 0; k < 4; ++k)
      if (!b.get(im.qvec[k])) return b.truncated("the rotation of image " + std::to_string(im.id));
    for (int k = 0; k < 3; ++k)
      if (!b.get(im.tvec[k])) return b.truncated("the translation of image " + std::to_string(im.id));
    if (!b.get(im.camera_id)) return b.truncated("the camera id of image " + std::to_string(im.id));
    if (!b.get_string(im.name)) return b.truncated("the NUL-terminated name of image " + std::to_string(im.id));
    uint64_t np = 0;
    if (!b.get(np)) return b.truncated("the observation count of image " + std::to_string(im.id));
    if (!b.fits(np, 24)) return b.too_many(np, "observations of image " + std::to_string(im.id));
    im.points2d.resize(size_t(np));
    im.point3d_ids.resize(size_t(np));
    for (uint64_t k = 0; k < np; ++k)
      if (!b.get(im.points2d[k].x()) || !b.get(im.points2d[k].y()) || !b.get(im.point3d_ids[k]))
        return b.truncated("observation " + std::to_string(k) + " of image " + std::to_string(im.id));
    m.images.push_back(std::move(im));
  }
  return ok_status();
}

Status read_points_bin(const fs::path& path, ColmapModel& m) {
  auto file = open_counted(path, "point", 8 + 24 + 3 + 8 + 8);
  if (!file) return file.error();
  Bytes& b = file->bytes;
  const uint64_t n = file->count;
  m.points.reserve(size_t(n));
  for (uint64_t i = 0; i < n; ++i) {
    ColmapPoint p;
    uint64_t track = 0;
    if (!b.get(p.id) || !b.get(p.xyz.x()) || !b.get(p.xyz.y()) || !b.get(p.xyz.z()) || !b.get(p.rgb[0]) ||
        !b.get(p.rgb[1]) || !b.get(p.rgb[2]) || !b.get(p.error) || !b.get(track))
      return b.truncated("point " + std::to_string(i));
    if (!b.fits(track, 8)) return b.too_many(track, "track entries of point " + std::to_string(p.id));
    p.track.resize(size_t(track));
    for (auto& [image, index] : p.track)
      if (!b.get(image) || !b.get(index)) return b.truncated("the track of point " + std::to_string(p.id));
    m.points.push_back(std::move(p));
  }
  return ok_status();
}

// Text files: '#' comments; images.txt has two lines per image (the second may be empty).
struct TextLines {
  std::string file;
  std::vector<std::string> lines;
  std::vector<int> numbers;  // 1-based line number of each kept line
};

Result<TextLines> read_lines(const fs::path& path, bool keep_empty) {
  auto data = read_whole(path);
  if (!data) return data.error();
  TextLines t{path.string(), {}, {}};
  std::istringstream in(*data);
  std::string line;
  int no = 0;
  while (std::getline(in, line)) {
    ++no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.empty() && line[0] == '#') continue;
    if (line.empty() && !keep_empty) continue;
    t.lines.push_back(line);
    t.numbers.push_back(no);
  }
  return t;
}

Status read_cameras_txt(const fs::path& path, ColmapModel& m) {
  auto t = read_lines(path, false);
  if (!t) return t.error();
  for (size_t i = 0; i < t->lines.size(); ++i) {
    std::istringstream ls(t->lines[i]);
    ColmapCamera c;
    if (!(ls >> c.id >> c.model >> c.width >> c.height))
      return fail(t->file, ": line ", t->numbers[i], ": expected CAMERA_ID MODEL WIDTH HEIGHT PARAMS...");
    const int np = params_of_model(c.model);
    if (np < 0) return fail(t->file, ": line ", t->numbers[i], ": camera ", c.id, " has unknown model '", c.model, "'");
    c.params.resize(size_t(np));
    for (double& p : c.params)
      if (!(ls >> p)) return fail(t->file, ": line ", t->numbers[i], ": camera ", c.id, " (", c.model, ") needs ", np, " parameters");
    if (c.width <= 0 || c.height <= 0) return fail(t->file, ": line ", t->numbers[i], ": camera size must be positive");
    m.cameras.push_back(std::move(c));
  }
  return ok_status();
}

Status read_images_txt(const fs::path& path, ColmapModel& m) {
  auto t = read_lines(path, true);
  if (!t) return t.error();
  // Drop empty lines before an image line (e.g. trailing newlines), but not the points line after it.
  for (size_t i = 0; i < t->lines.size();) {
    if (t->lines[i].empty()) { ++i; continue; }
    std::istringstream ls(t->lines[i]);
    ColmapImage im;
    if (!(ls >> im.id >> im.qvec[0] >> im.qvec[1] >> im.qvec[2] >> im.qvec[3] >> im.tvec[0] >> im.tvec[1] >>
          im.tvec[2] >> im.camera_id >> im.name))
      return fail(t->file, ": line ", t->numbers[i], ": expected IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME");
    if (i + 1 < t->lines.size()) {
      std::istringstream ps(t->lines[i + 1]);
      double x, y;
      int64_t id;
      while (ps >> x >> y >> id) {
        im.points2d.emplace_back(x, y);
        im.point3d_ids.push_back(id);
      }
      if (!ps.eof()) return fail(t->file, ": line ", t->numbers[i + 1], ": expected triples X Y POINT3D_ID");
    }
    m.images.push_back(std::move(im));
    i += 2;
  }
  return ok_status();
}

Status read_points_txt(const fs::path& path, ColmapModel& m) {
  auto t = read_lines(path, false);
  if (!t) return t.error();
  for (size_t i = 0; i < t->lines.size(); ++i) {
    std::istringstream ls(t->lines[i]);
    ColmapPoint p;
    int r, g, bl;
    if (!(ls >> p.id >> p.xyz.x() >> p.xyz.y() >> p.xyz.z() >> r >> g >> bl >> p.error) || r < 0 || r > 255 ||
        g < 0 || g > 255 || bl < 0 || bl > 255)
      return fail(t->file, ": line ", t->numbers[i], ": expected POINT3D_ID X Y Z R G B ERROR TRACK...");
    p.rgb = {uint8_t(r), uint8_t(g), uint8_t(bl)};
    uint32_t image, index;
    while (ls >> image >> index) p.track.emplace_back(image, index);
    m.points.push_back(std::move(p));
  }
  return ok_status();
}

}  // namespace

Result<DistortedCamera> colmap_lens(const ColmapCamera& c) {
  using Kind = LensDistortion::Kind;
  const int expected = params_of_model(c.model);
  if (expected < 0 || c.params.size() != size_t(expected))
    return fail("camera ", c.id, " (", c.model, ") has ", c.params.size(), " parameters, expected ", expected);
  const auto& p = c.params;
  DistortedCamera out;
  Intrinsics& in = out.intrinsics;
  LensDistortion& l = out.lens;
  in.width = c.width, in.height = c.height;
  // Models with one focal length: f cx cy ...; the others fx fy cx cy ...
  auto single = [&] { in.fx = in.fy = p[0], in.cx = p[1], in.cy = p[2]; };
  auto pair = [&] { in.fx = p[0], in.fy = p[1], in.cx = p[2], in.cy = p[3]; };
  if (c.model == "SIMPLE_PINHOLE") single();
  else if (c.model == "PINHOLE") pair();
  else if (c.model == "SIMPLE_RADIAL") single(), l.kind = Kind::radial_tangential, l.k[0] = p[3];
  else if (c.model == "RADIAL") single(), l.kind = Kind::radial_tangential, l.k[0] = p[3], l.k[1] = p[4];
  else if (c.model == "OPENCV" || c.model == "FULL_OPENCV") {
    pair();
    l.kind = Kind::radial_tangential;
    l.k[0] = p[4], l.k[1] = p[5], l.p1 = p[6], l.p2 = p[7];
    if (c.model == "FULL_OPENCV") l.k[2] = p[8], l.d = {p[9], p[10], p[11]};
  } else if (c.model == "OPENCV_FISHEYE") pair(), l.kind = Kind::fisheye, l.k = {p[4], p[5], p[6], p[7]};
  else if (c.model == "SIMPLE_RADIAL_FISHEYE") single(), l.kind = Kind::fisheye, l.k[0] = p[3];
  else if (c.model == "RADIAL_FISHEYE") single(), l.kind = Kind::fisheye, l.k[0] = p[3], l.k[1] = p[4];
  else
    return fail("camera ", c.id, " uses the camera model ", c.model,
                ", which is not supported (supported: SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, OPENCV, "
                "FULL_OPENCV, OPENCV_FISHEYE, SIMPLE_RADIAL_FISHEYE, RADIAL_FISHEYE)");
  if (!(in.fx > 0) || !(in.fy > 0)) return fail("camera ", c.id, " (", c.model, ") has a focal length that is not positive");
  for (double v : p)
    if (!std::isfinite(v)) return fail("camera ", c.id, " (", c.model, ") has a parameter that is not finite");
  return out;
}

Result<ColmapModel> read_colmap_model(const fs::path& dir) {
  ColmapModel m;
  std::error_code ec;
  const bool binary = fs::is_regular_file(dir / "cameras.bin", ec);
  if (!binary && !fs::is_regular_file(dir / "cameras.txt", ec))
    return fail(dir.string(), ": no COLMAP model here (cameras.bin or cameras.txt)");
  m.format = binary ? "binary" : "text";
  const char* ext = binary ? ".bin" : ".txt";
  for (const char* name : {"images", "points3D"})
    if (!fs::is_regular_file(dir / (std::string(name) + ext), ec))
      return fail((dir / (std::string(name) + ext)).string(), ": missing (COLMAP models have cameras, images and points3D)");
  Status s = binary ? read_cameras_bin(dir / "cameras.bin", m) : read_cameras_txt(dir / "cameras.txt", m);
  if (s) s = binary ? read_images_bin(dir / "images.bin", m) : read_images_txt(dir / "images.txt", m);
  if (s) s = binary ? read_points_bin(dir / "points3D.bin", m) : read_points_txt(dir / "points3D.txt", m);
  if (!s) return s.error();
  return m;
}

}  // namespace cine

#include "cine/project/project.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "cine/atomic_file.h"
#include "cine/project/project_keys.h"

namespace cine {
namespace {

using json = nlohmann::json;

std::string shown(const json& v) {
  std::string s = v.dump();
  if (s.size() > 60) s = s.substr(0, 57) + "...";
  return s;
}

// Reads values out of one JSON object, naming every problem by JSON pointer.
class Reader {
 public:
  Reader(const std::string& label, const json& obj, std::string at) : label_(label), obj_(obj), at_(std::move(at)) {}

  Status object_check(const std::vector<const char*>& known) const {
    if (!obj_.is_object()) return error(at_, "expected an object", obj_);
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      bool ok = false;
      for (const char* k : known) ok = ok || it.key() == k;
      if (!ok) {
        std::string list;
        for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
        return fail(label_, ": ", at_, "/", it.key(), ": unknown key (expected one of: ", list, ")");
      }
    }
    return ok_status();
  }
  bool has(const char* key) const { return obj_.is_object() && obj_.contains(key); }
  const json& at(const char* key) const { return obj_.at(key); }
  std::string path(const char* key) const { return at_ + "/" + key; }

  // Number in a range; lo/hi inclusive unless *_open. Absent: keeps `out` unless required.
  Status number(const char* key, double& out, double lo, double hi, bool lo_open = false, bool hi_open = false,
                bool required = false) const {
    if (!has(key)) return required ? fail(label_, ": ", path(key), ": missing (expected ", describe(lo, hi, lo_open, hi_open), ")") : ok_status();
    const json& v = obj_.at(key);
    if (!v.is_number()) return error(path(key), "expected " + describe(lo, hi, lo_open, hi_open), v);
    const double x = v.get<double>();
    const bool below = lo_open ? !(x > lo) : !(x >= lo), above = hi_open ? !(x < hi) : !(x <= hi);
    if (below || above || !std::isfinite(x)) return error(path(key), "expected " + describe(lo, hi, lo_open, hi_open), v);
    out = x;
    return ok_status();
  }
  Status integer(const char* key, int& out, int lo, int hi, bool required = false) const {
    if (!has(key))
      return required ? fail(label_, ": ", path(key), ": missing (expected an integer in [", lo, ", ", hi, "])") : ok_status();
    const json& v = obj_.at(key);
    if (!v.is_number_integer() || v.get<long long>() < lo || v.get<long long>() > hi)
      return error(path(key), "expected an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", v);
    out = v.get<int>();
    return ok_status();
  }
  Status seed(const char* key, uint64_t& out) const {
    if (!has(key)) return ok_status();
    const json& v = obj_.at(key);
    if (!v.is_number_unsigned()) return error(path(key), "expected an integer >= 0", v);
    out = v.get<uint64_t>();
    return ok_status();
  }
  Status boolean(const char* key, bool& out) const {
    if (!has(key)) return ok_status();
    const json& v = obj_.at(key);
    if (!v.is_boolean()) return error(path(key), "expected true or false", v);
    out = v.get<bool>();
    return ok_status();
  }
  Status string(const char* key, std::string& out, bool required = false) const {
    if (!has(key)) return required ? fail(label_, ": ", path(key), ": missing (expected a string)") : ok_status();
    const json& v = obj_.at(key);
    if (!v.is_string()) return error(path(key), "expected a string", v);
    out = v.get<std::string>();
    return ok_status();
  }
  // One of the names; writes its index.
  Status choice(const char* key, int& out, const std::vector<const char*>& names, bool required = false) const {
    std::string list;
    for (const char* n : names) list += std::string(list.empty() ? "" : ", ") + "\"" + n + "\"";
    if (!has(key)) return required ? fail(label_, ": ", path(key), ": missing (expected one of ", list, ")") : ok_status();
    const json& v = obj_.at(key);
    int i = 0;
    if (v.is_string())
      for (const char* n : names) {
        if (v.get<std::string>() == n) { out = i; return ok_status(); }
        ++i;
      }
    return error(path(key), "expected one of " + list, v);
  }
  template <class V>
  Status vec3(const char* key, V& out, bool nonzero = false, bool required = false) const {
    if (!has(key)) return required ? fail(label_, ": ", path(key), ": missing (expected an array of 3 numbers)") : ok_status();
    const json& v = obj_.at(key);
    const char* what = nonzero ? "expected an array of 3 numbers, not all zero" : "expected an array of 3 numbers";
    if (!v.is_array() || v.size() != 3) return error(path(key), what, v);
    V r;
    for (int a = 0; a < 3; ++a) {
      if (!v[a].is_number() || !std::isfinite(v[a].get<double>())) return error(path(key) + "/" + std::to_string(a), "expected a number", v[a]);
      r[a] = typename V::Scalar(v[a].get<double>());
    }
    if (nonzero && r.norm() == 0) return error(path(key), what, v);
    out = r;
    return ok_status();
  }

  Error error(const std::string& where, const std::string& expected, const json& found) const {
    return fail(label_, ": ", where, ": ", expected, ", found ", shown(found));
  }

 private:
  static std::string num(double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  }
  static std::string describe(double lo, double hi, bool lo_open, bool hi_open) {
    const bool no_lo = std::isinf(lo), no_hi = std::isinf(hi);
    if (no_lo && no_hi) return "a number";
    if (no_hi) return std::string("a number ") + (lo_open ? "> " : ">= ") + num(lo);
    if (no_lo) return std::string("a number ") + (hi_open ? "< " : "<= ") + num(hi);
    return std::string("a number in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
  }
  const std::string& label_;
  const json& obj_;
  std::string at_;
};

#define CINE_TRY(expr)            \
  do {                            \
    if (auto st_ = (expr); !st_) return st_.error(); \
  } while (0)

// One key of a table: the Reader check its type asks for, with the row's range.
struct ReadVisitor {
  const Reader& rd;
  const ParamInfo& info;
  bool required;
  const ParamRange& r() const { return info.range; }
  Status operator()(const CustomRef&) const { return ok_status(); }
  Status operator()(double* v) const {
    if (info.null_when_negative && rd.has(info.key) && rd.at(info.key).is_null()) return ok_status();
    if (info.auto_when_negative && rd.has(info.key) && !rd.at(info.key).is_number()) {
      if (rd.at(info.key) != json("auto"))
        return rd.error(rd.path(info.key), "expected " + param_expectation(info, v) + " or \"auto\"", rd.at(info.key));
      *v = -1;
      return ok_status();
    }
    return rd.number(info.key, *v, r().lo, r().hi, r().lo_open, r().hi_open, required);
  }
  Status operator()(float* v) const {
    double d = *v;
    if (auto st = rd.number(info.key, d, r().lo, r().hi, r().lo_open, r().hi_open, required); !st) return st;
    *v = float(d);
    return ok_status();
  }
  Status operator()(int* v) const { return rd.integer(info.key, *v, int(r().lo), int(r().hi), required); }
  Status operator()(bool* v) const { return rd.boolean(info.key, *v); }
  Status operator()(uint64_t* v) const { return rd.seed(info.key, *v); }
  Status operator()(std::string* v) const { return rd.string(info.key, *v, required); }
  template <class V>
  Status vec(V& v) const {
    if (auto st = rd.vec3(info.key, v, info.nonzero, required); !st) return st;
    if (r().bounded() && !check_param(info, &v, ""))
      return rd.error(rd.path(info.key), "expected " + param_expectation(info, &v), rd.at(info.key));
    return ok_status();
  }
  Status operator()(Eigen::Vector3d* v) const { return vec(*v); }
  Status operator()(Eigen::Vector3f* v) const { return vec(*v); }
  Status operator()(const ChoiceRef& c) const {
    int i = c.get(c.object);
    if (auto st = rd.choice(info.key, i, info.names, required); !st) return st;
    c.set(c.object, i);
    return ok_status();
  }
};

Status read_param(const Reader& rd, const ParamInfo& info, const ParamRef& ref, bool required) {
  return std::visit(ReadVisitor{rd, info, required}, ref);
}

// Reads one object through its table: the unknown-key check, then every key of the variant the
// first row selects (if it selects one) in the table's order. `custom` reads the custom keys.
template <class S>
Status read_params(const std::string& label, const json& j, const std::string& at, const ParamTable<S>& t, S& s,
                   const std::function<Status(const Reader&, const char* key)>& custom = {}) {
  Reader rd(label, j, at);
  size_t first = 0;
  if (!t.empty() && t[0].info.selects_variant) {
    if (!j.is_object()) return rd.error(at, "expected an object", j);
    CINE_TRY(read_param(rd, t[0].info, t[0].ref(s), true));
    first = 1;
  }
  std::vector<const char*> known;
  for (const auto& row : t)
    if (param_applies(t, row, s)) known.push_back(row.info.key);
  CINE_TRY(rd.object_check(known));
  for (size_t i = first; i < t.size(); ++i) {
    const Param<S>& row = t[i];
    if (!param_applies(t, row, s)) continue;
    const ParamRef ref = row.ref(s);
    if (std::holds_alternative<CustomRef>(ref)) {
      if (custom) CINE_TRY(custom(rd, row.info.key));
      continue;
    }
    CINE_TRY(read_param(rd, row.info, ref, row.info.required || (row.required_when && row.required_when(s))));
  }
  return ok_status();
}

Status read_region(const std::string& label, const json& j, const std::string& at, FieldRegion& r) {
  r.global = false;
  return read_params(label, j, at, region_keys(), r);
}

Status read_arrows(const std::string& label, const Reader& rd, std::vector<Arrow>& out) {
  if (!rd.has("arrows") || !rd.at("arrows").is_array() || rd.at("arrows").empty())
    return rd.error(rd.path("arrows"), "expected a non-empty array of {\"position\": [x,y,z], \"force\": [x,y,z]}",
                    rd.has("arrows") ? rd.at("arrows") : json());
  const json& arr = rd.at("arrows");
  out.clear();
  for (size_t i = 0; i < arr.size(); ++i) {
    Reader ar(label, arr[i], rd.path("arrows") + "/" + std::to_string(i));
    CINE_TRY(ar.object_check({"position", "force"}));
    Arrow a;
    CINE_TRY(ar.vec3("position", a.position, false, true));
    CINE_TRY(ar.vec3("force", a.force, false, true));
    out.push_back(a);
  }
  return ok_status();
}

Status read_field(const std::string& label, const json& j, const std::string& at, FieldSpec& f) {
  CINE_TRY(read_params(label, j, at, field_keys(), f, [&](const Reader& rd, const char* key) -> Status {
    if (std::string(key) == "region" && rd.has("region"))
      return read_region(label, rd.at("region"), rd.path("region"), f.region);
    return ok_status();  // arrows: after the plain keys, below
  }));
  if (f.type == FieldType::painted) CINE_TRY(read_arrows(label, Reader(label, j, at), f.arrows));
  return ok_status();
}

// "anchor_mask" / "ranges": sorted, disjoint [begin, end) pairs or bare indices, each below
// "gaussians" (read before it). Touching ranges are joined, so the mask's runs are maximal.
Status read_mask_ranges(const Reader& rd, AnchorMask& m) {
  const std::string at = rd.path("ranges");
  const char* what = "expected an array of [begin, end) index pairs and single indices";
  if (!rd.has("ranges") || !rd.at("ranges").is_array()) return rd.error(at, what, rd.has("ranges") ? rd.at("ranges") : json());
  const json& arr = rd.at("ranges");
  m.ranges.clear();
  long long prev_end = 0;
  for (size_t i = 0; i < arr.size(); ++i) {
    const json& e = arr[i];
    const std::string ei = at + "/" + std::to_string(i);
    const bool single = e.is_number_integer();
    if (!single && !(e.is_array() && e.size() == 2 && e[0].is_number_integer() && e[1].is_number_integer()))
      return rd.error(ei, "expected an index or a [begin, end) pair of integers", e);
    const long long b = single ? e.get<long long>() : e[0].get<long long>();
    const long long end = single ? b + 1 : e[1].get<long long>();
    if (b < prev_end)
      return rd.error(single ? ei : ei + "/0",
                      "expected an index >= " + std::to_string(prev_end) + " (ranges sorted and disjoint)", single ? e : e[0]);
    if (end <= b) return rd.error(ei + "/1", "expected end > begin " + std::to_string(b), e[1]);
    if (end > m.gaussians)
      return rd.error(single ? ei : ei + "/1",
                      std::string(single ? "expected an index < " : "expected an end <= ") + std::to_string(m.gaussians) +
                          " (anchor_mask/gaussians)",
                      single ? e : e[1]);
    if (!m.ranges.empty() && m.ranges.back().end == b) m.ranges.back().end = uint32_t(end);
    else m.ranges.push_back({uint32_t(b), uint32_t(end)});
    prev_end = end;
  }
  return ok_status();
}

json mask_ranges_json(const AnchorMask& m) {
  json arr = json::array();
  for (const IndexRange& r : m.ranges) {
    if (r.end == r.begin + 1) arr.push_back(r.begin);  // a single Gaussian: its index
    else arr.push_back(json::array({r.begin, r.end}));
  }
  return arr;
}

// "export" / "camera", and its optional "view" (which sets has_view).
Status read_export_camera(const std::string& label, const json& j, const std::string& at, ExportCameraSettings& c) {
  CINE_TRY(read_params(label, j, at, export_camera_keys(), c, [&](const Reader& rd, const char* key) -> Status {
    if (std::string(key) != "view" || !rd.has("view")) return ok_status();
    c.has_view = true;
    CINE_TRY(read_params(label, rd.at("view"), rd.path("view"), export_view_keys(), c));
    if (c.eye == c.target) return rd.error(rd.path("view") + "/eye", "expected a point other than the target", rd.at("view").at("eye"));
    return ok_status();
  }));
  if (c.mode == ExportCameraSettings::Mode::view && !c.has_view)
    return Reader(label, j, at).error(at + "/mode", "\"view\" needs a \"view\" object with eye and target", j.at("mode"));
  return ok_status();
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }

json field_json(const FieldSpec& f) {
  json j;
  params_to_json(field_keys(), f, j);
  if (!f.region.global) params_to_json(region_keys(), f.region, j["region"]);
  if (f.type == FieldType::painted) {
    json arr = json::array();
    for (const auto& a : f.arrows) arr.push_back({{"position", vec(a.position)}, {"force", vec(a.force)}});
    j["arrows"] = arr;
  }
  return j;
}

// Reads the optional section `key` of the top level through its table.
template <class S>
Status read_section(const std::string& label, const json& j, const char* key, const ParamTable<S>& t, S& s) {
  if (!j.contains(key)) return ok_status();
  return read_params(label, j.at(key), std::string("/") + key, t, s);
}

template <class S>
json section_json(const ParamTable<S>& t, const S& s) {
  json j = json::object();
  params_to_json(t, s, j);
  return j;
}

}  // namespace

Result<Project> project_from_json(const json& j, const std::string& label) {
  Project p;
  Reader top(label, j, "");
  CINE_TRY(top.object_check({"format", "version", "scene", "physics", "clustering", "graph", "fields", "anchors",
                             "anchor_mask", "pinned_clusters", "loop", "posing", "camera", "render", "export"}));
  std::string format;
  CINE_TRY(top.string("format", format, true));
  if (format != "cinesplat-project") return top.error("/format", "expected \"cinesplat-project\"", j.at("format"));
  // Version 1 is version 2 without anchor_mask; a file read is the current version in memory.
  const bool versioned = j.contains("version") && j.at("version").is_number_integer();
  const long long version = versioned ? j.at("version").get<long long>() : 0;
  if (version < 1 || version > kProjectVersion)
    return top.error("/version", "expected 1 to " + std::to_string(kProjectVersion) + " (the versions this build reads)",
                     j.contains("version") ? j.at("version") : json());
  if (version < 2 && top.has("anchor_mask"))
    return top.error("/anchor_mask", "expected no anchor_mask in a version 1 file (new in version 2)", json(version));
  CINE_TRY(top.string("scene", p.scene, true));
  // Files written before `physics.coefficients` existed (versions 1 and 2 without the key) were
  // simulated with k and zeta per Gaussian: they keep that reading. Every file written now names
  // the key, so nothing needed a version bump.
  p.model.physics.coefficients = CoefficientReading::absolute;
  CINE_TRY(read_section(label, j, "physics", physics_keys(), p.model.physics));
  CINE_TRY(read_section(label, j, "clustering", clustering_keys(), p.model));
  CINE_TRY(read_section(label, j, "graph", graph_keys(), p.model.graph));
  if (top.has("fields")) {
    const json& arr = j.at("fields");
    if (!arr.is_array()) return top.error("/fields", "expected an array of fields", arr);
    for (size_t i = 0; i < arr.size(); ++i) {
      FieldSpec f;
      CINE_TRY(read_field(label, arr[i], "/fields/" + std::to_string(i), f));
      p.model.fields.push_back(std::move(f));
    }
  }
  if (top.has("anchors")) {
    const json& arr = j.at("anchors");
    if (!arr.is_array()) return top.error("/anchors", "expected an array of anchor regions", arr);
    for (size_t i = 0; i < arr.size(); ++i) {
      const std::string at = "/anchors/" + std::to_string(i);
      AnchorRegion a;
      CINE_TRY(read_params(label, arr[i], at, anchor_keys(), a));
      if (a.shape == AnchorRegion::Shape::box && !(a.min.array() <= a.max.array()).all())
        return top.error(at + "/max", "expected max >= min on every axis", arr[i].at("max"));
      p.model.anchors.push_back(a);
    }
  }
  if (top.has("anchor_mask")) {
    CINE_TRY(read_params(label, j.at("anchor_mask"), "/anchor_mask", anchor_mask_keys(), p.model.anchor_mask,
                         [&](const Reader& rd, const char* key) -> Status {
                           return std::string(key) == "ranges" ? read_mask_ranges(rd, p.model.anchor_mask) : ok_status();
                         }));
  }
  if (top.has("pinned_clusters")) {
    const json& arr = j.at("pinned_clusters");
    if (!arr.is_array()) return top.error("/pinned_clusters", "expected an array of cluster ids", arr);
    for (size_t i = 0; i < arr.size(); ++i) {
      if (!arr[i].is_number_integer() || arr[i].get<long long>() < 0 || arr[i].get<long long>() > 100000000)
        return top.error("/pinned_clusters/" + std::to_string(i), "expected a cluster id (an integer >= 0)", arr[i]);
      p.model.pinned_clusters.push_back(arr[i].get<int>());
    }
  }
  CINE_TRY(read_section(label, j, "loop", loop_keys(), p.loop));
  CINE_TRY(read_section(label, j, "posing", posing_keys(), p.posing));
  CINE_TRY(read_section(label, j, "camera", camera_keys(), p.camera));
  CINE_TRY(read_section(label, j, "render", render_keys(), p.render));
  if (j.contains("export"))
    CINE_TRY(read_params(label, j.at("export"), "/export", export_keys(), p.export_settings,
                         [&](const Reader& rd, const char* key) -> Status {
                           if (std::string(key) != "camera" || !rd.has("camera")) return ok_status();
                           return read_export_camera(label, rd.at("camera"), rd.path("camera"), p.export_settings.camera);
                         }));
  // Cross-field checks through the model's own validation (names the parameter).
  if (auto st = check_physics_params(p.model.physics); !st) return fail(label, ": /physics: ", st.message());
  return p;
}

json project_to_json(const Project& p) {
  json j;
  j["format"] = "cinesplat-project";
  j["version"] = kProjectVersion;
  j["scene"] = p.scene;
  j["physics"] = section_json(physics_keys(), p.model.physics);
  j["clustering"] = section_json(clustering_keys(), p.model);
  j["graph"] = section_json(graph_keys(), p.model.graph);
  j["fields"] = json::array();
  for (const auto& f : p.model.fields) j["fields"].push_back(field_json(f));
  j["anchors"] = json::array();
  for (const auto& a : p.model.anchors) j["anchors"].push_back(section_json(anchor_keys(), a));
  if (!p.model.anchor_mask.empty()) {  // absent while nothing is painted
    j["anchor_mask"] = section_json(anchor_mask_keys(), p.model.anchor_mask);
    j["anchor_mask"]["ranges"] = mask_ranges_json(p.model.anchor_mask);
  }
  j["pinned_clusters"] = p.model.pinned_clusters;
  j["loop"] = section_json(loop_keys(), p.loop);
  j["posing"] = section_json(posing_keys(), p.posing);
  j["camera"] = section_json(camera_keys(), p.camera);
  j["render"] = section_json(render_keys(), p.render);
  j["export"] = section_json(export_keys(), p.export_settings);
  const ExportCameraSettings& cam = p.export_settings.camera;
  j["export"]["camera"] = section_json(export_camera_keys(), cam);
  if (cam.has_view) j["export"]["camera"]["view"] = section_json(export_view_keys(), cam);
  return j;
}

Result<Project> read_project(const std::filesystem::path& path) {
  const std::string label = path.filename().string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return fail(path.string(), ": cannot open the project file");
  std::stringstream ss;
  ss << in.rdbuf();
  json j;
  try {
    j = json::parse(ss.str());
  } catch (const json::parse_error& e) {
    return fail(label, ": byte ", e.byte > 0 ? e.byte - 1 : 0, ": invalid JSON (", e.what(), ")");  // 0-based offset
  } catch (const json::exception& e) {  // out_of_range: a number past a double's range (1e400)
    return fail(label, ": invalid JSON (", e.what(), ")");
  }
  return project_from_json(j, label);
}

namespace {

// An array with no object inside, on one line: "[0.0, 1.0, 2.0]", "[[0, 120], 131]".
std::string inline_json(const json& v) {
  if (!v.is_array()) return v.dump();
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + inline_json(v[i]);
  return out + "]";
}

bool holds_object(const json& v) {
  if (v.is_object()) return true;
  if (v.is_array())
    for (const json& e : v)
      if (holds_object(e)) return true;
  return false;
}

// As json::dump(2), except that arrays without objects stay on one line, wrapped before 100
// columns: vectors read as [x, y, z] and the anchor mask's ranges take a few bytes each, not a
// line each.
void write_json_text(const json& v, int indent, std::string& out) {
  const std::string pad(size_t(indent) + 2, ' ');
  if (v.is_array() && !holds_object(v)) {
    out += '[';
    size_t line_start = out.rfind('\n') == std::string::npos ? 0 : out.rfind('\n') + 1;
    for (size_t i = 0; i < v.size(); ++i) {
      const std::string item = inline_json(v[i]);
      if (i > 0) {
        out += ',';
        if (out.size() - line_start + item.size() + 2 > 100) out += '\n', line_start = out.size(), out += pad;
        else out += ' ';
      }
      out += item;
    }
    out += ']';
    return;
  }
  if ((!v.is_object() && !v.is_array()) || v.empty()) {
    out += v.dump();
    return;
  }
  const bool object = v.is_object();
  out += object ? "{\n" : "[\n";
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it, first = false) {
    out += first ? "" : ",\n";
    out += pad;
    if (object) out += json(it.key()).dump() + ": ";
    write_json_text(it.value(), indent + 2, out);
  }
  out += '\n';
  out.append(size_t(indent), ' ');
  out += object ? '}' : ']';
}

}  // namespace

std::string project_text(const Project& p) {
  std::string out;
  write_json_text(project_to_json(p), 0, out);
  return out + "\n";
}

Status write_project(const std::filesystem::path& path, const Project& p) {
  // The text is made and written while the temporary is open, in chunks: a kill at any moment of a
  // save finds the temporary (empty or partial) beside the untouched old file, never a mixed file.
  return write_file_atomic(path, [&](std::ostream& out) -> Status {
    const std::string text = project_text(p);
    constexpr size_t kChunk = 4096;
    for (size_t at = 0; at < text.size() && out; at += kChunk)
      out.write(text.data() + at, std::streamsize(std::min(kChunk, text.size() - at)));
    return ok_status();
  });
}

std::filesystem::path project_relative(const std::filesystem::path& project_path, const std::string& rel) {
  const std::filesystem::path r(rel);
  if (r.is_absolute()) return r;
  return project_path.parent_path() / r;
}

}  // namespace cine

#include "cine/project/project.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "cine/atomic_file.h"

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

  Status object_check(std::initializer_list<const char*> known) const {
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
  Status number_f(const char* key, float& out, double lo, double hi, bool lo_open = false) const {
    double d = out;
    if (auto st = number(key, d, lo, hi, lo_open); !st) return st;
    out = float(d);
    return ok_status();
  }
  Status integer(const char* key, int& out, int lo, int hi) const {
    if (!has(key)) return ok_status();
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
  Status choice(const char* key, int& out, std::initializer_list<const char*> names, bool required = false) const {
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

constexpr double kInf = std::numeric_limits<double>::infinity();

#define CINE_TRY(expr)            \
  do {                            \
    if (auto st_ = (expr); !st_) return st_.error(); \
  } while (0)

Status read_region(const std::string& label, const json& j, const std::string& at, FieldRegion& r) {
  Reader rd(label, j, at);
  CINE_TRY(rd.object_check({"center", "radius", "falloff"}));
  r.global = false;
  CINE_TRY(rd.vec3("center", r.center, false, true));
  CINE_TRY(rd.number("radius", r.radius, 0, kInf, false, false, true));
  CINE_TRY(rd.number("falloff", r.falloff, 0, kInf));
  return ok_status();
}

Status read_field(const std::string& label, const json& j, const std::string& at, FieldSpec& f) {
  Reader probe(label, j, at);
  if (!j.is_object()) return probe.error(at, "expected an object", j);
  int type = 0;
  CINE_TRY(probe.choice("type", type, {"wind", "spiral", "oscillatory", "noise", "painted"}, true));
  f.type = FieldType(type);
  Reader rd(label, j, at);
  switch (f.type) {
    case FieldType::wind:
      CINE_TRY(rd.object_check({"type", "strength", "seed", "region", "direction", "gust", "gust_frequency", "gust_wavelength"}));
      break;
    case FieldType::spiral:
      CINE_TRY(rd.object_check({"type", "strength", "seed", "region", "axis", "center", "tangential", "radial", "axial"}));
      break;
    case FieldType::oscillatory:
      CINE_TRY(rd.object_check({"type", "strength", "seed", "region", "direction", "frequency", "phase", "wavelength"}));
      break;
    case FieldType::noise:
      CINE_TRY(rd.object_check({"type", "strength", "seed", "region", "noise_scale", "frequency", "temporally_coherent"}));
      break;
    case FieldType::painted:
      CINE_TRY(rd.object_check({"type", "strength", "seed", "region", "arrows", "fit", "mlp_iterations", "rbf_radius"}));
      break;
  }
  CINE_TRY(rd.number("strength", f.strength, 0, kInf));
  CINE_TRY(rd.seed("seed", f.seed));
  if (rd.has("region")) CINE_TRY(read_region(label, rd.at("region"), rd.path("region"), f.region));
  CINE_TRY(rd.vec3("direction", f.direction, true));
  CINE_TRY(rd.number("gust", f.gust, 0, kInf));
  CINE_TRY(rd.number("gust_frequency", f.gust_frequency, 0, kInf));
  CINE_TRY(rd.number("gust_wavelength", f.gust_wavelength, 0, kInf));
  CINE_TRY(rd.vec3("axis", f.axis, true));
  CINE_TRY(rd.vec3("center", f.center));
  CINE_TRY(rd.number("tangential", f.tangential, -kInf, kInf));
  CINE_TRY(rd.number("radial", f.radial, -kInf, kInf));
  CINE_TRY(rd.number("axial", f.axial, -kInf, kInf));
  CINE_TRY(rd.number("frequency", f.frequency, 0, kInf));
  CINE_TRY(rd.number("phase", f.phase, -kInf, kInf));
  CINE_TRY(rd.number("wavelength", f.wavelength, 0, kInf));
  CINE_TRY(rd.number("noise_scale", f.noise_scale, 0, kInf, true));
  CINE_TRY(rd.boolean("temporally_coherent", f.temporally_coherent));
  int fit = int(f.fit);
  CINE_TRY(rd.choice("fit", fit, {"mlp", "rbf"}));
  f.fit = PaintedFit(fit);
  CINE_TRY(rd.integer("mlp_iterations", f.mlp_iterations, 1, 100000));
  CINE_TRY(rd.number("rbf_radius", f.rbf_radius, 0, kInf));
  if (f.type == FieldType::painted) {
    if (!rd.has("arrows") || !rd.at("arrows").is_array() || rd.at("arrows").empty())
      return rd.error(rd.path("arrows"), "expected a non-empty array of {\"position\": [x,y,z], \"force\": [x,y,z]}",
                      rd.has("arrows") ? rd.at("arrows") : json());
    const json& arr = rd.at("arrows");
    f.arrows.clear();
    for (size_t i = 0; i < arr.size(); ++i) {
      Reader ar(label, arr[i], rd.path("arrows") + "/" + std::to_string(i));
      CINE_TRY(ar.object_check({"position", "force"}));
      Arrow a;
      CINE_TRY(ar.vec3("position", a.position, false, true));
      CINE_TRY(ar.vec3("force", a.force, false, true));
      f.arrows.push_back(a);
    }
  }
  return ok_status();
}

json vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json vecf(const Eigen::Vector3f& v) { return json::array({double(v.x()), double(v.y()), double(v.z())}); }

json field_json(const FieldSpec& f) {
  json j;
  j["type"] = field_type_name(f.type);
  j["strength"] = f.strength;
  j["seed"] = f.seed;
  if (!f.region.global) j["region"] = {{"center", vec(f.region.center)}, {"radius", f.region.radius}, {"falloff", f.region.falloff}};
  switch (f.type) {
    case FieldType::wind:
      j["direction"] = vec(f.direction), j["gust"] = f.gust, j["gust_frequency"] = f.gust_frequency;
      j["gust_wavelength"] = f.gust_wavelength;
      break;
    case FieldType::spiral:
      j["axis"] = vec(f.axis), j["center"] = vec(f.center), j["tangential"] = f.tangential, j["radial"] = f.radial;
      j["axial"] = f.axial;
      break;
    case FieldType::oscillatory:
      j["direction"] = vec(f.direction), j["frequency"] = f.frequency, j["phase"] = f.phase, j["wavelength"] = f.wavelength;
      break;
    case FieldType::noise:
      j["noise_scale"] = f.noise_scale, j["frequency"] = f.frequency, j["temporally_coherent"] = f.temporally_coherent;
      break;
    case FieldType::painted: {
      json arr = json::array();
      for (const auto& a : f.arrows) arr.push_back({{"position", vec(a.position)}, {"force", vec(a.force)}});
      j["arrows"] = arr, j["fit"] = painted_fit_name(f.fit), j["mlp_iterations"] = f.mlp_iterations;
      j["rbf_radius"] = f.rbf_radius;
      break;
    }
  }
  return j;
}

}  // namespace

Result<Project> project_from_json(const json& j, const std::string& label) {
  Project p;
  Reader top(label, j, "");
  CINE_TRY(top.object_check({"format", "version", "scene", "physics", "clustering", "graph", "fields", "anchors",
                             "pinned_clusters", "loop", "posing", "camera", "render", "export"}));
  std::string format;
  CINE_TRY(top.string("format", format, true));
  if (format != "cinesplat-project") return top.error("/format", "expected \"cinesplat-project\"", j.at("format"));
  if (!j.contains("version") || !j.at("version").is_number_integer() || j.at("version").get<long long>() != kProjectVersion)
    return top.error("/version", "expected " + std::to_string(kProjectVersion) + " (the version this build reads)",
                     j.contains("version") ? j.at("version") : json());
  CINE_TRY(top.string("scene", p.scene, true));
  if (top.has("physics")) {
    Reader r(label, j.at("physics"), "/physics");
    CINE_TRY(r.object_check({"dt", "steps_per_frame", "C_k", "C_zeta", "stiffness", "damping", "density", "confidence",
                             "rest_elastic", "rest_damping", "graph_elastic", "graph_damping", "graph_scale",
                             "restore_orientation", "own_inertia", "integrator", "force_sampling", "active_set",
                             "wake_threshold", "energy_bound"}));
    PhysicsParams& ph = p.model.physics;
    CINE_TRY(r.number("dt", ph.dt, 0, 10, true));
    CINE_TRY(r.integer("steps_per_frame", ph.steps_per_frame, 1, 10000));
    CINE_TRY(r.number("C_k", ph.C_k, 0, kInf));
    CINE_TRY(r.number("C_zeta", ph.C_zeta, 0, kInf));
    if (r.has("stiffness") && !r.at("stiffness").is_null()) CINE_TRY(r.number("stiffness", ph.stiffness, 0, kInf));
    if (r.has("damping") && !r.at("damping").is_null()) CINE_TRY(r.number("damping", ph.damping, 0, kInf));
    CINE_TRY(r.number("density", ph.mass.density, 0, kInf, true));
    CINE_TRY(r.number("confidence", ph.mass.confidence, 0, 1, true, true));
    CINE_TRY(r.boolean("rest_elastic", ph.rest_elastic));
    CINE_TRY(r.boolean("rest_damping", ph.rest_damping));
    CINE_TRY(r.boolean("graph_elastic", ph.graph_elastic));
    CINE_TRY(r.boolean("graph_damping", ph.graph_damping));
    CINE_TRY(r.number("graph_scale", ph.graph_scale, 0, kInf));
    CINE_TRY(r.boolean("restore_orientation", ph.restore_orientation));
    CINE_TRY(r.boolean("own_inertia", ph.own_inertia));
    int integ = int(ph.integrator);
    CINE_TRY(r.choice("integrator", integ, {"explicit_euler", "semi_implicit_euler", "implicit_euler"}));
    ph.integrator = Integrator(integ);
    int samp = int(ph.sampling);
    CINE_TRY(r.choice("force_sampling", samp, {"sigma_points", "per_gaussian"}));
    ph.sampling = ForceSampling(samp);
    CINE_TRY(r.boolean("active_set", ph.active_set));
    CINE_TRY(r.number("wake_threshold", ph.wake_threshold, 0, kInf));
    CINE_TRY(r.number("energy_bound", ph.energy_bound, 1, kInf, true));
  }
  if (top.has("clustering")) {
    Reader r(label, j.at("clustering"), "/clustering");
    CINE_TRY(r.object_check({"voxel_size", "color_weight", "iterations", "connect_cell", "min_cluster_size", "per_gaussian"}));
    ClusterParams& c = p.model.clustering;
    CINE_TRY(r.number("voxel_size", c.voxel_size, 0, kInf));
    CINE_TRY(r.number("color_weight", c.color_weight, 0, kInf));
    CINE_TRY(r.integer("iterations", c.iterations, 0, 100));
    CINE_TRY(r.number("connect_cell", c.connect_cell, 0.05, 4, true));
    CINE_TRY(r.integer("min_cluster_size", c.min_cluster_size, 1, 1000000));
    CINE_TRY(r.boolean("per_gaussian", p.model.per_gaussian));
  }
  if (top.has("graph")) {
    Reader r(label, j.at("graph"), "/graph");
    CINE_TRY(r.object_check({"k", "mode"}));
    CINE_TRY(r.integer("k", p.model.graph.k, 0, 64));
    int mode = int(p.model.graph.mode);
    CINE_TRY(r.choice("mode", mode, {"knn", "global"}));
    p.model.graph.mode = GraphMode(mode);
  }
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
      Reader r(label, arr[i], at);
      if (!arr[i].is_object()) return r.error(at, "expected an object", arr[i]);
      int shape = 0;
      CINE_TRY(r.choice("shape", shape, {"box", "sphere"}, true));
      AnchorRegion a;
      a.shape = AnchorRegion::Shape(shape);
      if (a.shape == AnchorRegion::Shape::box) {
        CINE_TRY(r.object_check({"shape", "min", "max"}));
        CINE_TRY(r.vec3("min", a.min, false, true));
        CINE_TRY(r.vec3("max", a.max, false, true));
        if (!(a.min.array() <= a.max.array()).all()) return r.error(at + "/max", "expected max >= min on every axis", arr[i].at("max"));
      } else {
        CINE_TRY(r.object_check({"shape", "center", "radius"}));
        CINE_TRY(r.vec3("center", a.center, false, true));
        CINE_TRY(r.number("radius", a.radius, 0, kInf, false, false, true));
      }
      p.model.anchors.push_back(a);
    }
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
  if (top.has("loop")) {
    Reader r(label, j.at("loop"), "/loop");
    CINE_TRY(r.object_check({"frames", "fps", "mode"}));
    CINE_TRY(r.integer("frames", p.loop.frames, 2, 100000));
    CINE_TRY(r.number("fps", p.loop.fps, 0, 1000, true));
    int mode = int(p.loop.mode);
    CINE_TRY(r.choice("mode", mode, {"blend", "pingpong", "forward"}));
    p.loop.mode = LoopMode(mode);
  }
  if (top.has("posing")) {
    Reader r(label, j.at("posing"), "/posing");
    CINE_TRY(r.object_check({"mode", "sigma_voxels"}));
    int mode = p.posing.skinned ? 1 : 0;
    CINE_TRY(r.choice("mode", mode, {"rigid", "skinned"}));
    p.posing.skinned = mode == 1;
    CINE_TRY(r.number("sigma_voxels", p.posing.skinning.sigma_voxels, 0, 100, true));
  }
  if (top.has("camera")) {
    Reader r(label, j.at("camera"), "/camera");
    CINE_TRY(r.object_check({"mode", "eye", "target", "up", "fov_y_deg"}));
    int mode = 0;
    CINE_TRY(r.choice("mode", mode, {"auto", "look_at"}));
    p.camera.automatic = mode == 0;
    CINE_TRY(r.vec3("eye", p.camera.eye, false, !p.camera.automatic));
    CINE_TRY(r.vec3("target", p.camera.target, false, !p.camera.automatic));
    CINE_TRY(r.vec3("up", p.camera.up, true));
    CINE_TRY(r.number_f("fov_y_deg", p.camera.fov_y_deg, 0, 180, true));
  }
  if (top.has("render")) {
    Reader r(label, j.at("render"), "/render");
    CINE_TRY(r.object_check({"width", "height", "background"}));
    CINE_TRY(r.integer("width", p.render.width, 1, 16384));
    CINE_TRY(r.integer("height", p.render.height, 1, 16384));
    CINE_TRY(r.vec3("background", p.render.background));
    if (!((p.render.background.array() >= 0).all() && (p.render.background.array() <= 1).all()))
      return top.error("/render/background", "expected 3 numbers in [0, 1]", j.at("render").at("background"));
  }
  if (top.has("export")) {
    Reader r(label, j.at("export"), "/export");
    CINE_TRY(r.object_check({"path", "crf"}));
    CINE_TRY(r.string("path", p.export_settings.path));
    CINE_TRY(r.integer("crf", p.export_settings.crf, 0, 51));
  }
  // Cross-field checks through the model's own validation (names the parameter).
  if (auto st = check_physics_params(p.model.physics); !st) return fail(label, ": /physics: ", st.message());
  return p;
}

json project_to_json(const Project& p) {
  json j;
  j["format"] = "cinesplat-project";
  j["version"] = kProjectVersion;
  j["scene"] = p.scene;
  const PhysicsParams& ph = p.model.physics;
  j["physics"] = {{"dt", ph.dt},
                  {"steps_per_frame", ph.steps_per_frame},
                  {"C_k", ph.C_k},
                  {"C_zeta", ph.C_zeta},
                  {"stiffness", ph.stiffness >= 0 ? json(ph.stiffness) : json()},
                  {"damping", ph.damping >= 0 ? json(ph.damping) : json()},
                  {"density", ph.mass.density},
                  {"confidence", ph.mass.confidence},
                  {"rest_elastic", ph.rest_elastic},
                  {"rest_damping", ph.rest_damping},
                  {"graph_elastic", ph.graph_elastic},
                  {"graph_damping", ph.graph_damping},
                  {"graph_scale", ph.graph_scale},
                  {"restore_orientation", ph.restore_orientation},
                  {"own_inertia", ph.own_inertia},
                  {"integrator", integrator_name(ph.integrator)},
                  {"force_sampling", ph.sampling == ForceSampling::sigma_points ? "sigma_points" : "per_gaussian"},
                  {"active_set", ph.active_set},
                  {"wake_threshold", ph.wake_threshold},
                  {"energy_bound", ph.energy_bound}};
  const ClusterParams& c = p.model.clustering;
  j["clustering"] = {{"voxel_size", c.voxel_size},     {"color_weight", c.color_weight},
                     {"iterations", c.iterations},     {"connect_cell", c.connect_cell},
                     {"min_cluster_size", c.min_cluster_size}, {"per_gaussian", p.model.per_gaussian}};
  j["graph"] = {{"k", p.model.graph.k}, {"mode", p.model.graph.mode == GraphMode::knn ? "knn" : "global"}};
  j["fields"] = json::array();
  for (const auto& f : p.model.fields) j["fields"].push_back(field_json(f));
  j["anchors"] = json::array();
  for (const auto& a : p.model.anchors) {
    if (a.shape == AnchorRegion::Shape::box) j["anchors"].push_back({{"shape", "box"}, {"min", vec(a.min)}, {"max", vec(a.max)}});
    else j["anchors"].push_back({{"shape", "sphere"}, {"center", vec(a.center)}, {"radius", a.radius}});
  }
  j["pinned_clusters"] = p.model.pinned_clusters;
  j["loop"] = {{"frames", p.loop.frames}, {"fps", p.loop.fps}, {"mode", loop_mode_name(p.loop.mode)}};
  j["posing"] = {{"mode", p.posing.skinned ? "skinned" : "rigid"}, {"sigma_voxels", p.posing.skinning.sigma_voxels}};
  j["camera"] = {{"mode", p.camera.automatic ? "auto" : "look_at"}, {"eye", vecf(p.camera.eye)},
                 {"target", vecf(p.camera.target)}, {"up", vecf(p.camera.up)}, {"fov_y_deg", double(p.camera.fov_y_deg)}};
  j["render"] = {{"width", p.render.width}, {"height", p.render.height}, {"background", vecf(p.render.background)}};
  j["export"] = {{"path", p.export_settings.path}, {"crf", p.export_settings.crf}};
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
  }
  return project_from_json(j, label);
}

Status write_project(const std::filesystem::path& path, const Project& p) {
  return write_file_atomic(path, project_to_json(p).dump(2) + "\n");
}

std::filesystem::path project_relative(const std::filesystem::path& project_path, const std::string& rel) {
  const std::filesystem::path r(rel);
  if (r.is_absolute()) return r;
  return project_path.parent_path() / r;
}

}  // namespace cine

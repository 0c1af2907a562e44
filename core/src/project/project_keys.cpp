// The project file's key tables, and the API checks they drive (declared beside their structs in
// cine/physics/*.h, defined here so that the file and the API accept the same ranges).
#include "cine/project/project_keys.h"

namespace cine {
namespace {

#define KEY CINE_PARAM_MEMBER

constexpr ParamRange in(double lo, double hi, bool lo_open = false, bool hi_open = false) { return {lo, hi, lo_open, hi_open}; }
constexpr unsigned only(std::initializer_list<int> variants) {
  unsigned m = 0;
  for (int v : variants) m |= 1u << v;
  return m;
}
constexpr unsigned wind = only({int(FieldType::wind)}), spiral = only({int(FieldType::spiral)}),
                   oscillatory = only({int(FieldType::oscillatory)}), noise = only({int(FieldType::noise)}),
                   painted = only({int(FieldType::painted)});
constexpr unsigned box = only({int(AnchorRegion::Shape::box)}), sphere = only({int(AnchorRegion::Shape::sphere)});

template <class S>
ParamTable<S> joined(ParamTable<S> a, const ParamTable<S>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

}  // namespace

const ParamTable<MassParams>& mass_keys() {
  static const ParamTable<MassParams> t = {
      {{.key = "density", .doc = "rho of eq. 12 (mass per scene unit^3)", .range = above(0)}, KEY(density)},
      {{.key = "confidence", .doc = "lambda of eq. 12", .range = in(0, 1, true, true)}, KEY(confidence)},
  };
  return t;
}

const ParamTable<PhysicsParams>& physics_keys() {
  static const ParamTable<PhysicsParams> t = [] {
    const ParamTable<PhysicsParams> head = {
        {{.key = "dt", .doc = "paper's Delta t, simulated seconds per frame", .range = in(0, 10, true)}, KEY(dt)},
        {{.key = "steps_per_frame", .doc = "sub-steps (h = dt / steps_per_frame; k and zeta stay those of dt)",
          .range = in(1, 10000)},
         KEY(steps_per_frame)},
        {{.key = "C_k", .doc = "eq. 24: k = C_k min(1/dt^2, 1/dt)", .range = at_least(0)}, KEY(C_k)},
        {{.key = "C_zeta", .doc = "eq. 24: zeta = C_zeta min(1/dt^2, 1/dt)", .range = at_least(0)}, KEY(C_zeta)},
        {{.key = "coefficient_dt",
          .doc = "the Delta t of eq. 24 (null: dt); set it to change dt (the loop's duration) and keep k and zeta",
          .range = above(0), .null_when_negative = true},
         KEY(coefficient_dt)},
        {{.key = "coefficients",
          .doc = "how k and zeta act on a Gaussian of mass m: `per_mass` F = -m (k dx + zeta v) (appendix C), "
                 "`absolute` F = -k dx - zeta v (physics.md measures both); a file without the key reads `absolute`, "
                 "what files meant before the key existed (every file written names it)",
          .names = {"per_mass", "absolute"}},
         KEY(coefficients)},
        {{.key = "stiffness", .doc = "k overriding eq. 24, read as `coefficients` says (null: use eq. 24)",
          .range = at_least(0), .null_when_negative = true},
         KEY(stiffness)},
        {{.key = "damping", .doc = "zeta overriding eq. 24, read as `coefficients` says (null: use eq. 24)",
          .range = at_least(0), .null_when_negative = true},
         KEY(damping)},
    };
    const ParamTable<PhysicsParams> tail = {
        {{.key = "rest_elastic", .doc = "eq. 9 pull to rest"}, KEY(rest_elastic)},
        {{.key = "rest_damping", .doc = "eq. 10 damping of the pull to rest"}, KEY(rest_damping)},
        {{.key = "graph_elastic", .doc = "springs along the cluster graph (the paper's ablation switch)"}, KEY(graph_elastic)},
        {{.key = "graph_damping", .doc = "dampers along the cluster graph (the paper's ablation switch)"}, KEY(graph_damping)},
        {{.key = "graph_scale", .doc = "edge stiffness = graph_scale k (n_a + n_b) / 2, likewise zeta", .range = at_least(0)},
         KEY(graph_scale)},
        {{.key = "restore_orientation", .doc = "the pull to rest also applies its torque (physics.md)"}, KEY(restore_orientation)},
        {{.key = "own_inertia", .doc = "add each Gaussian's own ellipsoid inertia"}, KEY(own_inertia)},
        {{.key = "integrator", .doc = "`explicit_euler` is the paper's",
          .names = {"explicit_euler", "semi_implicit_euler", "implicit_euler"}},
         KEY(integrator)},
        {{.key = "force_sampling", .doc = "6 sigma points per cluster, or the exact sum over its Gaussians (slower)",
          .names = {"sigma_points", "per_gaussian"}},
         KEY(sampling)},
        {{.key = "active_set", .doc = "freeze clusters no field reaches until a moving neighbour pulls them"}, KEY(active_set)},
        {{.key = "wake_threshold",
          .doc = "fraction of the scene size a neighbour's pull must displace a frozen cluster by to wake it",
          .range = at_least(0)},
         KEY(wake_threshold)},
        {{.key = "energy_bound", .doc = "runaway bound, x the energy of moving every cluster by the scene size",
          .range = above(1)},
         KEY(energy_bound)},
    };
    return joined(joined(head, nested_params<PhysicsParams>(mass_keys(), [](PhysicsParams& p) -> MassParams& { return p.mass; })),
                  tail);
  }();
  return t;
}

const ParamTable<ClusterParams>& cluster_param_keys() {
  static const ParamTable<ClusterParams> t = {
      {{.key = "voxel_size",
        .doc = "seed grid spacing (scene units); 0: bounds diagonal / 20; `\"auto\"`: the cheapest voxel size and "
               "sub-steps whose estimated error is under auto_tolerance (physics.md, Model size)",
        .range = at_least(0), .auto_when_negative = true},
       KEY(voxel_size)},
      {{.key = "auto_tolerance", .doc = "voxel_size `\"auto\"`: RMS position error allowed, fraction of the RMS motion",
        .range = in(0.001, 1)},
       KEY(auto_tolerance)},
      {{.key = "adaptive",
        .doc = "finer clusters where the motion strains, coarser where it is rigid or still, at the uniform count"},
       KEY(adaptive)},
      {{.key = "color_weight", .doc = "D^2 = (\\|dp\\| / voxel)^2 + (color_weight \\|dc\\|)^2, colours in [0,1]",
        .range = at_least(0)},
       KEY(color_weight)},
      {{.key = "iterations", .doc = "refinement rounds", .range = in(0, 100)}, KEY(iterations)},
      {{.key = "connect_cell", .doc = "connectivity cell width as a fraction of voxel_size", .range = in(0.05, 4, true)},
       KEY(connect_cell)},
      {{.key = "min_cluster_size", .doc = "connected pieces smaller than this merge into an adjacent cluster",
        .range = in(1, 1000000)},
       KEY(min_cluster_size)},
  };
  return t;
}

const ParamTable<ModelInputs>& clustering_keys() {
  static const ParamTable<ModelInputs> t = joined(
      nested_params<ModelInputs>(cluster_param_keys(), [](ModelInputs& m) -> ClusterParams& { return m.clustering; }),
      {{{.key = "per_gaussian", .doc = "no clustering: every Gaussian its own body (the reference; slow)"},
        KEY(per_gaussian)}});
  return t;
}

const ParamTable<GraphParams>& graph_keys() {
  static const ParamTable<GraphParams> t = {
      {{.key = "k", .doc = "neighbours per cluster", .range = in(0, 64)}, KEY(k)},
      {{.key = "mode", .doc = "k nearest neighbours, or all pairs (at most 4000 clusters)", .names = {"knn", "global"}},
       KEY(mode)},
  };
  return t;
}

const ParamTable<FieldRegion>& region_keys() {
  static const ParamTable<FieldRegion> t = {
      {{.key = "center", .doc = "centre of the region", .required = true}, KEY(center)},
      {{.key = "radius", .doc = "weight 1 within radius (scene units)", .range = at_least(0), .required = true},
       KEY(radius)},
      {{.key = "falloff", .doc = "smoothstep from 1 to 0 between radius and radius + falloff", .range = at_least(0)},
       KEY(falloff)},
  };
  return t;
}

const ParamTable<FieldSpec>& field_keys() {
  static const ParamTable<FieldSpec> t = {
      {{.key = "type", .doc = "what kind of field", .names = {"wind", "spiral", "oscillatory", "noise", "painted"},
        .required = true, .selects_variant = true},
       KEY(type)},
      {{.key = "strength", .doc = "force per Gaussian (scene units)", .range = at_least(0)}, KEY(strength)},
      {{.key = "seed", .doc = "wind gusts, noise, MLP initialisation"}, KEY(seed)},
      {{.key = "region", .doc = "`region` below; absent: everywhere (painted: the arrows' bounding sphere)",
        .custom_type = "object"},
       [](FieldSpec&) -> ParamRef { return CustomRef{}; }},
      {{.key = "direction", .doc = "wind / wave direction", .nonzero = true, .variants = wind | oscillatory}, KEY(direction)},
      {{.key = "gust", .doc = "relative gust amplitude", .range = at_least(0), .variants = wind}, KEY(gust)},
      {{.key = "gust_frequency", .doc = "Hz", .range = at_least(0), .variants = wind}, KEY(gust_frequency)},
      {{.key = "gust_wavelength", .doc = "scene units; 0: gusts everywhere at once", .range = at_least(0), .variants = wind},
       KEY(gust_wavelength)},
      {{.key = "shear", .doc = "vertical shear: the wind times max(0, 1 + shear (h - shear_height)), h the height "
                               "along `up`; relative change per scene unit",
        .variants = wind},
       KEY(shear)},
      {{.key = "shear_height", .doc = "scene units along `up` where the shear factor is 1", .variants = wind},
       KEY(shear_height)},
      {{.key = "up", .doc = "the shear's height axis", .nonzero = true, .variants = wind}, KEY(up)},
      {{.key = "axis", .doc = "spiral axis", .nonzero = true, .variants = spiral}, KEY(axis)},
      {{.key = "center", .doc = "a point on the spiral axis", .variants = spiral}, KEY(center)},
      {{.key = "tangential", .doc = "force around the axis", .variants = spiral}, KEY(tangential)},
      {{.key = "radial", .doc = "force away from the axis (+ outward)", .variants = spiral}, KEY(radial)},
      {{.key = "axial", .doc = "force along the axis", .variants = spiral}, KEY(axial)},
      {{.key = "noise_scale", .doc = "spatial cell (scene units)", .range = above(0), .variants = noise}, KEY(noise_scale)},
      {{.key = "frequency", .doc = "Hz", .range = at_least(0), .variants = oscillatory | noise}, KEY(frequency)},
      {{.key = "phase", .doc = "radians", .variants = oscillatory}, KEY(phase)},
      {{.key = "wavelength", .doc = "scene units; 0: uniform phase", .range = at_least(0), .variants = oscillatory},
       KEY(wavelength)},
      {{.key = "temporally_coherent", .doc = "smooth in time, or a fresh value every 1/frequency seconds",
        .variants = noise},
       KEY(temporally_coherent)},
      {{.key = "distribution", .doc = "`uniform` value noise in [-1, 1], or `gaussian`: N(0, strength^2) per component "
                                      "at every point and time (paper §4.3)",
        .names = {"uniform", "gaussian"}, .variants = noise},
       KEY(distribution)},
      {{.key = "arrows", .doc = "non-empty, `[{\"position\": [x,y,z], \"force\": [x,y,z]}]`", .required = true,
        .variants = painted, .custom_type = "array"},
       [](FieldSpec&) -> ParamRef { return CustomRef{}; }},
      {{.key = "fit", .doc = "`mlp` (the paper's) or radial basis functions", .names = {"mlp", "rbf"}, .variants = painted},
       KEY(fit)},
      {{.key = "mlp_iterations", .doc = "Adam iterations of the MLP fit", .range = in(1, 100000), .variants = painted},
       KEY(mlp_iterations)},
      {{.key = "rbf_radius", .doc = "kernel width; 0: twice the mean arrow spacing", .range = at_least(0),
        .variants = painted},
       KEY(rbf_radius)},
  };
  return t;
}

const ParamTable<AnchorRegion>& anchor_keys() {
  static const ParamTable<AnchorRegion> t = {
      {{.key = "shape", .doc = "Gaussians inside never move", .names = {"box", "sphere"}, .required = true,
        .selects_variant = true},
       KEY(shape)},
      {{.key = "min", .doc = "box corner", .required = true, .variants = box}, KEY(min)},
      {{.key = "max", .doc = "box corner, >= min on every axis", .required = true, .variants = box}, KEY(max)},
      {{.key = "center", .doc = "sphere centre", .required = true, .variants = sphere}, KEY(center)},
      {{.key = "radius", .doc = "sphere radius", .range = at_least(0), .required = true, .variants = sphere}, KEY(radius)},
  };
  return t;
}

const ParamTable<AnchorMask>& anchor_mask_keys() {
  static const ParamTable<AnchorMask> t = {
      {{.key = "gaussians", .doc = "Gaussians of the scene it was painted on (a scene with another count is refused)",
        .range = in(1, 2147483647), .required = true},
       KEY(gaussians)},
      {{.key = "ranges",
        .doc = "anchored Gaussians, indices in the scene file's order: sorted, disjoint `[begin, end)` pairs, a bare "
               "index for a single one (`[[0, 120], 131, [140, 152]]`), each < `gaussians`",
        .required = true, .custom_type = "array"},
       [](AnchorMask&) -> ParamRef { return CustomRef{}; }},
  };
  return t;
}

const ParamTable<LoopParams>& loop_keys() {
  static const ParamTable<LoopParams> t = {
      {{.key = "frames", .doc = "loop length N: the video has frames 0..N-1", .range = in(2, 100000)}, KEY(frames)},
      {{.key = "fps", .doc = "playback rate (simulated time per frame is physics dt)", .range = in(0, 1000, true)},
       KEY(fps)},
      {{.key = "mode",
        .doc = "eq. 16 blend of a forward and a backward run, ping-pong, no loop, or periodic (fields made periodic "
               "in the loop, cycles until the motion repeats; seamless, [physics.md](physics.md) Loops)",
        .names = {"blend", "pingpong", "forward", "periodic"}},
       KEY(mode)},
      {{.key = "max_cycles", .doc = "periodic: at most this many cycles of the loop, the first from rest",
        .range = in(2, 1000)},
       KEY(max_cycles)},
      {{.key = "tolerance", .doc = "periodic: done when a cycle's start moves by at most this x the median frame step",
        .range = in(0, 1e9, true)},
       KEY(tolerance)},
  };
  return t;
}

const ParamTable<PosingSettings>& posing_keys() {
  static const ParamTable<PosingSettings> t = {
      {{.key = "mode",
        .doc = "each Gaussian follows its own cluster, or a blend of its own and neighbouring clusters' transforms "
               "([physics.md](physics.md) choice 2), or the same blend of each cluster's affine fit to its graph "
               "neighbours' motion (bends and stretches with them; [lab.md](lab.md) local error), or the skinned "
               "blend relaxed by a few sweeps of the per-Gaussian elastic network ([physics.md](physics.md) choice "
               "2), or its own cluster plus a per-Gaussian offset simulated from its own field force and mass "
               "(secondary motion: the lowest local error of the clustered posings, at more simulation time; "
               "[lab.md](lab.md), the local-error goal)",
        .names = {"rigid", "skinned", "affine", "relaxed", "secondary"}},
       KEY(mode)},
      {{.key = "sigma_voxels", .doc = "the skinned, affine or relaxed blend's kernel width in voxels", .range = in(0, 100, true)},
       KEY(skinning.sigma_voxels)},
      {{.key = "iterations", .doc = "relaxed: block-Jacobi sweeps of the per-Gaussian network per frame", .range = in(0, 100)},
       KEY(relax.iterations)},
      {{.key = "sweeps", .doc = "secondary: block-Jacobi sweeps of the Gaussian-level springs per simulated frame",
        .range = in(1, 100)},
       KEY(secondary.sweeps)},
  };
  return t;
}

const ParamTable<CameraSettings>& camera_keys() {
  static const ParamTable<CameraSettings> t = {
      {{.key = "mode", .doc = "the 3/4 view framing the scene, or `eye`, `target`", .names = {"auto", "look_at"}},
       [](CameraSettings& c) -> ParamRef { return flag_choice_ref<0>(c.automatic); }},
      {{.key = "eye", .doc = "camera position (look_at)"}, KEY(eye), [](const CameraSettings& c) { return !c.automatic; }},
      {{.key = "target", .doc = "looked-at point (look_at)"}, KEY(target), [](const CameraSettings& c) { return !c.automatic; }},
      {{.key = "up", .doc = "up direction", .nonzero = true}, KEY(up)},
      {{.key = "fov_y_deg", .doc = "vertical field of view, degrees", .range = in(0, 180, true)}, KEY(fov_y_deg)},
  };
  return t;
}

const ParamTable<RenderSettings>& render_keys() {
  static const ParamTable<RenderSettings> t = {
      {{.key = "width", .doc = "pixels", .range = in(1, 16384)}, KEY(width)},
      {{.key = "height", .doc = "pixels", .range = in(1, 16384)}, KEY(height)},
      {{.key = "background", .doc = "RGB", .range = in(0, 1)}, KEY(background)},
  };
  return t;
}

const ParamTable<ExportSettings>& export_keys() {
  static const ParamTable<ExportSettings> t = {
      {{.key = "path", .doc = "the video (.mp4 .gif .webm, or a folder for PNGs), relative to the project file's folder"},
       KEY(path)},
      {{.key = "crf", .doc = "H.264 quality (lower is better)", .range = in(0, 51)}, KEY(crf)},
      {{.key = "width", .doc = "pixels; 0: the render width", .range = in(0, 16384)}, KEY(width)},
      {{.key = "height", .doc = "pixels; 0: the render height", .range = in(0, 16384)}, KEY(height)},
      {{.key = "frames", .doc = "video frames; 0: one loop; more repeat the loop", .range = in(0, 100000)}, KEY(frames)},
      {{.key = "camera", .doc = "the export camera, `export` / `camera` below", .custom_type = "object"},
       [](ExportSettings&) -> ParamRef { return CustomRef{}; }},
  };
  return t;
}

const ParamTable<ExportCameraSettings>& export_camera_keys() {
  static const ParamTable<ExportCameraSettings> t = {
      {{.key = "mode",
        .doc = "the project's camera, the `view` below, a slow orbit or a dolly of it (cine/project/export_camera.h)",
        .names = {"project", "view", "orbit", "dolly"}},
       KEY(mode)},
      {{.key = "degrees", .doc = "orbit: 360 (or a multiple) turns at constant speed; less swings +-degrees/2",
        .range = in(0, 3600, true)},
       KEY(orbit_degrees)},
      {{.key = "dolly", .doc = "dolly: in by this fraction of the distance at mid-video, and back", .range = in(0, 0.9, true)},
       KEY(dolly)},
      {{.key = "view", .doc = "a given view (the editor's): the camera of `view`, the start of orbit / dolly; absent: the project's camera",
        .custom_type = "object"},
       [](ExportCameraSettings&) -> ParamRef { return CustomRef{}; }},
  };
  return t;
}

const ParamTable<ExportCameraSettings>& export_view_keys() {
  static const ParamTable<ExportCameraSettings> t = {
      {{.key = "eye", .doc = "camera position", .required = true}, KEY(eye)},
      {{.key = "target", .doc = "looked-at point", .required = true}, KEY(target)},
      {{.key = "up", .doc = "up direction", .nonzero = true}, KEY(up)},
      {{.key = "fov_y_deg", .doc = "vertical field of view, degrees", .range = in(0, 180, true, true)}, KEY(fov_y_deg)},
  };
  return t;
}

Status check_export_camera_params(const ExportCameraSettings& s) {
  if (auto st = check_params(export_camera_keys(), s, "export camera "); !st) return st;
  return s.has_view ? check_params(export_view_keys(), s, "export camera view ") : ok_status();
}

std::string project_keys_markdown() {
  std::string md;
  auto section = [&md](const char* title, const std::string& table) {
    md.append("\n## ").append(title).append("\n\n").append(table);
  };
  section("`physics`", params_markdown(physics_keys()));
  section("`clustering`", params_markdown(clustering_keys()));
  section("`graph`", params_markdown(graph_keys()));
  section("`fields` (each an object with `type`; fields add)", params_markdown(field_keys()));
  section("`region` of a field", params_markdown(region_keys()));
  section("`anchors` (each an object with `shape`)", params_markdown(anchor_keys()));
  section("`anchor_mask` (version 2)", params_markdown(anchor_mask_keys()));
  section("`loop`", params_markdown(loop_keys()));
  section("`posing`", params_markdown(posing_keys()));
  section("`camera`", params_markdown(camera_keys()));
  section("`render`", params_markdown(render_keys()));
  section("`export`", params_markdown(export_keys()));
  section("`export` / `camera`", params_markdown(export_camera_keys()));
  section("`export` / `camera` / `view`", params_markdown(export_view_keys()));
  return md;
}

Status check_mass_params(const MassParams& p) { return check_params(mass_keys(), p, ""); }
Status check_physics_params(const PhysicsParams& p) { return check_params(physics_keys(), p, "physics "); }
Status check_cluster_params(const ClusterParams& p) { return check_params(cluster_param_keys(), p, "clustering "); }
Status check_graph_params(const GraphParams& p) { return check_params(graph_keys(), p, "graph "); }
Status check_loop_params(const LoopParams& p) { return check_params(loop_keys(), p, "loop "); }

}  // namespace cine

#pragma once
// Rigid-cluster dynamics (paper §3.3-3.4): a constant model built once from the scene, a state
// per cluster (centre of mass, velocity, orientation, angular momentum), and a step from one state
// to the next. Linear motion by eq. 14 under external forces (fields) and internal forces: the
// per-Gaussian pull to rest (eqs. 9, 10, summed exactly over the rigid cluster) and springs with
// rest lengths along the cluster constraint graph. Torque from external forces (eq. 19), plus the
// pull to rest's torque when `restore_orientation` (docs/physics.md says why). Inertia is
// re-evaluated every step (eqs. 20-23, tensor form) and orientation advances by Rodrigues' formula
// (eq. 18). Coefficients by eq. 24.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "cine/physics/anchor_mask.h"
#include "cine/physics/cluster.h"
#include "cine/physics/fields.h"
#include "cine/physics/graph.h"
#include "cine/physics/mass.h"
#include "cine/result.h"
#include "cine/scene.h"

namespace cine {

enum class Integrator { explicit_euler, semi_implicit_euler, implicit_euler };
enum class ForceSampling { sigma_points, per_gaussian };
// How eq. 24's k and zeta (and `stiffness`, `damping`) act on a Gaussian of mass m:
// absolute: F = -k dx - zeta v, the same for every Gaussian; per_mass: F = -m (k dx + zeta v)
// (appendix C's Delta v = k Delta t + zeta Delta t, which drops m). docs/physics.md measures both.
enum class CoefficientReading { per_mass, absolute };
const char* integrator_name(Integrator i);

struct PhysicsParams {
  double dt = 0.1;              // paper's Delta t: one frame of simulated time, seconds
  int steps_per_frame = 1;      // sub-steps; the step is h = dt / steps_per_frame (k, zeta stay by dt)
  double C_k = 0.01;            // eq. 24: k = C_k min(1/dt^2, 1/dt)
  double C_zeta = 0.01;         // eq. 24: zeta = C_zeta min(1/dt^2, 1/dt)
  double coefficient_dt = -1.0; // the Delta t eq. 24 uses; < 0: dt (set it to change dt, the loop's
                                // simulated duration, without changing k and zeta: the material)
  double stiffness = -1.0;      // k per Gaussian; < 0: from eq. 24
  double damping = -1.0;        // zeta per Gaussian; < 0: from eq. 24
  // k, zeta per unit mass (issue 11's rule picks it, docs/physics.md); a project file without the
  // key reads `absolute`, what it meant when written (project.cpp)
  CoefficientReading coefficients = CoefficientReading::per_mass;
  MassParams mass;              // rho, lambda of eq. 12
  bool rest_elastic = true;     // eq. 9, pull of every Gaussian to its rest position
  bool rest_damping = true;     // eq. 10
  bool graph_elastic = true;    // springs with rest lengths along the cluster graph
  bool graph_damping = true;    // damping of the relative velocity along graph edges
  double graph_scale = 1.0;     // edge stiffness = graph_scale k (n_a + n_b) / 2 (and likewise zeta)
  bool restore_orientation = true;  // the pull to rest also applies its torque (restores orientation)
  bool own_inertia = true;      // include each Gaussian's own ellipsoid inertia
  Integrator integrator = Integrator::implicit_euler;
  ForceSampling sampling = ForceSampling::sigma_points;
  bool active_set = true;       // freeze clusters no field reaches until a moving neighbour pulls them
  double wake_threshold = 1e-4; // wake when the neighbours' pull would displace by this x scene extent
  double energy_bound = 1e4;    // runaway: energy > energy_bound x (energy of moving every cluster by the extent)
  double k() const;
  double zeta() const;
  double h() const { return dt / steps_per_frame; }
};
// The API checks take their ranges from the project file's key tables (project/project_keys.cpp).
Status check_physics_params(const PhysicsParams& p);

struct GraphParams {
  int k = 8;                    // neighbours per cluster
  GraphMode mode = GraphMode::knn;
};
Status check_graph_params(const GraphParams& p);

// Regions whose Gaussians never move (the still part of the cinemagraph).
struct AnchorRegion {
  enum class Shape { box, sphere } shape = Shape::box;
  Vec3d min = Vec3d::Zero(), max = Vec3d::Zero();  // box
  Vec3d center = Vec3d::Zero();                    // sphere
  double radius = 0.0;
  bool contains(const Vec3d& p) const;
};

struct ModelInputs {
  PhysicsParams physics;
  ClusterParams clustering;
  GraphParams graph;
  std::vector<FieldSpec> fields;
  std::vector<AnchorRegion> anchors;
  AnchorMask anchor_mask;             // Gaussians anchored one by one (the freeze brush), with the regions'
  std::vector<int> pinned_clusters;   // cluster ids held at rest (after clustering)
  bool per_gaussian = false;          // skip clustering: every Gaussian its own cluster (reference)
  std::vector<float> adaptive_strain; // (n) clustering.adaptive's strain; empty: from a pilot (model_estimate.h)
};

// What clustering.voxel_size "auto" chose (cine/physics/model_estimate.h), and the estimate.
struct ModelSizing {
  bool automatic = false;        // voxel_size "auto": voxel_size, steps_per_frame (and per_gaussian) were chosen
  double voxel_size = 0;         // the voxel size chosen (0: per Gaussian)
  int steps_per_frame = 1;       // the sub-steps chosen
  double estimated_error = -1;   // its estimated RMS error, fraction of the motion (< 0: not estimated)
  double tolerance = 0;          // auto_tolerance
  double pilot_seconds = 0;      // wall time of the estimate's pilot
};

struct PhysicsModel {
  PhysicsParams params;
  double k = 0, zeta = 0, h = 0;      // per-Gaussian coefficients, step size
  size_t gaussian_count = 0;
  Clustering clustering;
  ClusterBodies bodies;
  Graph graph;                        // cluster level
  std::vector<double> edge_k, edge_zeta;  // (E) spring stiffness and damping per graph edge
  std::vector<uint8_t> anchored;      // (n) Gaussian never moves: inside an anchor region or in the anchor mask
  std::vector<uint8_t> pinned;        // (K) cluster held at rest
  std::vector<uint8_t> influenced;    // (K) some field reaches the cluster at rest
  std::vector<Vec3d> sample_offset;   // (K x 6) sigma points of the member offsets, rest frame
  std::vector<double> sample_weight;  // (K) weight of each of the 6 points (n_k / 6)
  // (K) how the field is summed over the cluster (force_sums.h): 0 its 6 sigma points, 1 per
  // Gaussian (the field is not linear across it), 2 the sigma points of its parts (a split into
  // halves, quadrants or octants along its principal axes: not linear across the cluster, linear
  // enough across each part)
  std::vector<uint8_t> exact_sum;
  std::vector<uint32_t> octant_start;  // (K + 1) cluster k's parts' sigma points: octant_offset[6 * j], j in [start[k], start[k+1])
  std::vector<Vec3d> octant_offset;    // 6 per part, rest frame
  std::vector<double> octant_weight;   // per part, n_part / 6
  std::vector<float> rest_offset;     // (n x 3) p_i - com of its cluster, rest frame
  FieldSet fields;
  double extent = 1.0;                // scene size used for bounds, scene units
  double energy_scale = 1.0;          // energy of displacing every cluster's Gaussians by `extent`
  ModelSizing sizing;                 // set when clustering.voxel_size is "auto"
  size_t cluster_count() const { return bodies.size(); }
};

// With clustering.voxel_size "auto" (< 0) it first chooses the voxel size and sub-steps
// (choose_auto_model, cine/physics/model_estimate.h); with clustering.adaptive it clusters by
// adaptive_clustering at the uniform grid's count.
Result<PhysicsModel> build_physics_model(const SplatScene& scene, const ModelInputs& inputs);

// The sums over cluster k's Gaussians that the pull to rest (eqs. 9, 10) needs, each Gaussian
// weighted by what multiplies k and zeta on it: 1 (absolute) or its mass (per_mass). n = sum w,
// s = sum w r_i0, S = sum w r_i0 r_i0^T.
struct RestSums {
  double n = 0;
  Vec3d s = Vec3d::Zero();
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
};
RestSums rest_sums(const PhysicsModel& model, size_t k);

// Sets what follows from the coefficients alone (k, zeta, h, the graph springs' stiffness and
// damping, the runaway bound's energy scale) from model.params; build_physics_model and the
// editor's live update (project/model_update.cpp) share it.
void set_coefficient_terms(PhysicsModel& model);

struct SimState {
  double time = 0.0;                           // simulated seconds since rest
  int64_t step = 0;
  std::vector<Vec3d> position;                 // (K) centre of mass, scene units
  std::vector<Vec3d> velocity;                 // (K)
  std::vector<Eigen::Quaterniond> rotation;    // (K) orientation relative to rest
  std::vector<Vec3d> angular_momentum;         // (K) world frame, about the centre of mass
  std::vector<uint8_t> active;                 // (K) simulated this step (frozen clusters cost nothing)
  // (K) v - v_prev of the last implicit step: where the next step's conjugate gradients start
  // (a warm start; the solve still runs to its tolerance, so results agree to it). Empty: zero.
  std::vector<Vec3d> velocity_change;
  // (K) force sums in motion (force_sums.h: recheck_sums_in_motion): 1 where the model's sum
  // missed the per-Gaussian one at the cluster's last check, so it is summed per Gaussian until
  // the next; and the centre that check saw. Empty: no check yet (the model's marks, seen at rest).
  std::vector<uint8_t> sum_per_gaussian;
  std::vector<Vec3d> sum_checked_at;
};

SimState rest_state(const PhysicsModel& model);
// omega = I_world^-1 L with I_world = R I_rest R^T (eqs. 20-23 for a rigid cluster).
Vec3d angular_velocity(const PhysicsModel& model, const SimState& s, size_t k);
double total_energy(const PhysicsModel& model, const SimState& s);  // kinetic + elastic
Eigen::Matrix3d world_inertia(const PhysicsModel& model, const Eigen::Quaterniond& q, size_t k);

struct StepOptions {
  double field_time_offset = 0.0;   // fields see time offset + scale * state.time
  double field_time_scale = 1.0;    // -1: time-reversed forcing (the loop's backward run)
};

// Internal and external force and torque on each cluster at a state (for tests and diagnostics).
struct ClusterForces {
  std::vector<Vec3d> external, internal_rest, internal_graph;  // (K) forces
  std::vector<Vec3d> torque_external, torque_internal;         // (K) about each centre of mass
};
ClusterForces cluster_forces(const PhysicsModel& model, const SimState& s, const StepOptions& opts = {});

// One step of h. Fails (and leaves nothing changed) if the result is not finite or its energy
// runs away; the message names the step, the quantity, the bound and the parameter to blame.
Result<SimState> step(const PhysicsModel& model, const SimState& s, const StepOptions& opts = {});

// One step of an integrator on the damped oscillator x'' = -omega^2 x - gamma x' as a linear map
// of (x, h v): its amplification matrix, a function of omega h and gamma h only. The integrator is
// stable when the matrix's spectral radius is <= 1.
Eigen::Matrix2d amplification_matrix(Integrator integrator, double omega_h, double gamma_h);
double amplification_radius(Integrator integrator, double omega_h, double gamma_h);  // spectral radius

// Stability of the integrators for this model, from the amplification matrices of each cluster's
// stiffest mode: omega^2 = (k n + 2 sum k_e) / M, gamma = (zeta n + 2 sum zeta_e) / M (own pull to
// rest plus its springs with the neighbours moving the other way, a Gershgorin bound on the
// network), and of its own pull to rest alone; the worst cluster is the one with the largest radius
// for the model's integrator (for implicit Euler, for explicit Euler).
struct StabilityReport {
  size_t worst_cluster = 0;
  double omega2_h = 0, gamma = 0;   // omega^2 h and gamma of the worst cluster's stiffest mode
  double omega_h = 0;
  double explicit_radius = 0, semi_implicit_radius = 0, implicit_radius = 0;  // spectral radii, worst cluster
  bool explicit_stable = true, semi_implicit_stable = true;                   // radius <= 1
  std::string describe() const;
};
StabilityReport stability_report(const PhysicsModel& model);

// Runs `frames` frames of steps_per_frame steps each, recording the state after every frame
// (frame 0 = the initial state). On failure: returns the error, `states` holds the frames up to
// the last good one and `last_good` the last good state. A set `cancel` flag (checked once a
// frame) stops the run the same way, with the message "cancelled".
struct RunResult {
  bool ok = true;
  std::string message;
  std::vector<SimState> states;
  SimState last_good;
};
using Progress = std::function<void(int done, int total)>;
RunResult run_frames(const PhysicsModel& model, const SimState& start, int frames, const StepOptions& opts = {},
                     const Progress& progress = {}, const std::atomic<bool>* cancel = nullptr);

}  // namespace cine

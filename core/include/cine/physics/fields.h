#pragma once
// External force fields (paper §3.2): wind with gusts, spiral, oscillatory, noise, and a field
// painted from sparse arrows, fitted by the paper's MLP (two hidden layers, 128 and 64, positional
// encoding) or by radial-basis interpolation. Each field has a region of influence with a smooth
// falloff; fields add. A field returns a force per Gaussian (paper eq. 7: F_ext,i), scene units.
#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "cine/result.h"

namespace cine {

using Vec3d = Eigen::Vector3d;

enum class FieldType { wind, spiral, oscillatory, noise, painted };
enum class PaintedFit { mlp, rbf };
// The noise field's lattice values: uniform in [-1, 1] (value noise), or standard normal with the
// interpolation renormalised so that every point and time is exactly N(0, 1) (paper §4.3).
enum class NoiseDistribution { uniform, gaussian };

// Weight 1 within `radius` of `center`, smoothly (smoothstep) down to 0 at radius + falloff.
struct FieldRegion {
  bool global = true;  // no limit: weight 1 everywhere
  Vec3d center = Vec3d::Zero();
  double radius = 1.0;   // scene units, >= 0
  double falloff = 0.5;  // scene units, >= 0
  double weight(const Vec3d& p) const;
  // True if the region's support (radius + falloff) intersects the sphere (c, r).
  bool touches(const Vec3d& c, double r) const;
};

struct Arrow {
  Vec3d position = Vec3d::Zero();
  Vec3d force = Vec3d::Zero();
};

struct FieldSpec {
  FieldType type = FieldType::wind;
  FieldRegion region;
  double strength = 1.0;             // overall scale, >= 0
  uint64_t seed = 1;                 // wind gusts, noise, MLP initialisation
  // wind: strength * direction * (1 + gust * g(t * gust_frequency - (p . dir) / gust_wavelength)),
  // g a smooth zero-mean value noise in [-1, 1].
  Vec3d direction = Vec3d(1, 0, 0);
  double gust = 0.0;                 // relative gust amplitude, >= 0
  double gust_frequency = 0.5;       // Hz (simulation time)
  double gust_wavelength = 0.0;      // scene units; 0: gusts hit everywhere at once
  // Vertical shear (paper §4.3): the wind above is multiplied by max(0, 1 + shear * (h - shear_height)),
  // h = p . up / |up|: a linear profile, clamped so that the wind never reverses below the reference.
  // Linear, so a cluster's sigma-point force sum stays exact for it (eq. 19's wind torque appears).
  double shear = 0.0;                // relative change of strength per scene unit of height; 0: none
  double shear_height = 0.0;         // scene units along `up`: the height at which the factor is 1
  Vec3d up = Vec3d(0, 0, 1);         // the height axis (the demo scenes are z-up)
  // spiral around the line (center, axis): tangential, radial (+ outward) and axial parts.
  Vec3d axis = Vec3d(0, 0, 1);
  Vec3d center = Vec3d::Zero();
  double tangential = 1.0, radial = 0.0, axial = 0.0;
  // oscillatory: strength * sin(2 pi (frequency t - (p . dir) / wavelength) + phase) * dir.
  double frequency = 1.0;            // Hz; also the noise's temporal frequency
  double phase = 0.0;                // radians
  double wavelength = 0.0;           // scene units; 0: uniform phase
  // noise: zero-mean value noise per component, spatial cell `noise_scale`; temporally coherent
  // (smooth in time) or a fresh independent value every 1/frequency seconds. Uniform: values in
  // [-1, 1] (times strength); gaussian: N(0, strength^2) per component at every point and time.
  double noise_scale = 0.1;
  bool temporally_coherent = true;
  NoiseDistribution distribution = NoiseDistribution::uniform;
  // painted: sparse arrows fitted to a dense field.
  std::vector<Arrow> arrows;
  PaintedFit fit = PaintedFit::mlp;
  int mlp_iterations = 1500;
  double rbf_radius = 0.0;           // Gaussian kernel width; 0: twice the mean nearest-arrow spacing
  // > 0: every time dependence repeats with this period (seconds): the temporal noise lattices
  // (gusts, noise) wrap after period * frequency cells. Set by make_fields_periodic, which first
  // snaps the frequencies to whole multiples of 1 / period.
  double period = 0.0;
};

const char* field_type_name(FieldType t);
const char* painted_fit_name(PaintedFit f);
const char* noise_distribution_name(NoiseDistribution d);

// A small MLP f: R^3 -> R^3 with positional encoding, trained full-batch with Adam (deterministic).
struct Mlp {
  static constexpr int octaves = 2;                 // PE: u, sin(2^l pi u), cos(2^l pi u), l < octaves
  static constexpr int input = 3 + 6 * octaves;
  static constexpr int hidden1 = 128, hidden2 = 64;
  Eigen::MatrixXd w1, w2, w3;  // (hidden1 x input), (hidden2 x hidden1), (3 x hidden2)
  Eigen::VectorXd b1, b2, b3;
  Vec3d in_center = Vec3d::Zero();
  double in_scale = 1.0;   // u = (p - in_center) / in_scale
  double out_scale = 1.0;  // force = out_scale * net(u)
  Vec3d eval(const Vec3d& p) const;
  std::vector<Vec3d> eval_batch(const std::vector<Vec3d>& points) const;  // same values, matrix products
};
// Fits the MLP to the arrows; returns the final mean squared error (in units of out_scale^2). A
// set `cancel` flag (checked every iteration) stops it early and returns a negative number.
double fit_mlp(const std::vector<Arrow>& arrows, int iterations, uint64_t seed, Mlp& out,
               const std::atomic<bool>* cancel = nullptr);

// A compiled field: the spec plus what fitting produced.
struct CompiledField {
  FieldSpec spec;
  // painted / mlp: the net, and its values baked on a grid for fast trilinear evaluation.
  std::shared_ptr<const Mlp> mlp;
  Vec3d grid_min = Vec3d::Zero(), grid_cell = Vec3d::Ones();
  int grid_res = 0;
  std::vector<Vec3d> grid;  // (grid_res^3)
  // painted / rbf: weights per arrow, kernel width.
  std::vector<Vec3d> rbf_weights;
  double rbf_width = 1.0;
  // RMS force error at the arrows of what the simulation samples (for the MLP: the bake), scene
  // force units; the net's own error; for the MLP, the bake's largest deviation from the net at
  // the arrows and 512 points of its box, over the largest arrow force (the bake is the smallest
  // of 20^3, 28^3, 40^3 within 5%, else 40^3).
  double fit_error = 0.0;
  double net_fit_error = 0.0;
  double bake_error = 0.0;
  // painted: the spec the fit was made from (what FieldCompileOptions::reuse compares).
  std::shared_ptr<const FieldSpec> fitted_from;
  // wind: derived once by compile_fields for eval's hot path (false: eval derives them per point).
  bool derived = false;
  Vec3d unit_direction = Vec3d::UnitX();
  Vec3d unit_up = Vec3d::UnitZ();  // the shear's height axis
  uint64_t gust_hash = 0;   // the gust noise's lattice hash up to its time coordinate

  Vec3d eval(const Vec3d& p, double t) const;      // strength * region weight * field
  Vec3d eval_unbaked(const Vec3d& p, double t) const;  // painted/mlp through the net itself
};

struct FieldSet {
  std::vector<CompiledField> fields;
  Vec3d eval(const Vec3d& p, double t) const;
  bool touches(const Vec3d& c, double r) const;  // any field can reach the sphere (c, r)
  bool empty() const { return fields.empty(); }
};

// Makes every field's time dependence periodic with `period` seconds (the periodic loop mode):
// gust, oscillation and noise frequencies are snapped to the nearest whole multiple of 1 / period
// (at least one cycle where the frequency was not 0) and the temporal noise lattices wrap. Returns
// one notice per frequency that moved ("fields/0: gust_frequency 0.5 Hz -> 0.4167 Hz ...").
std::vector<std::string> make_fields_periodic(FieldSet& set, double period);
// True if every field already repeats with `period` (nothing for make_fields_periodic to do).
bool fields_periodic(const FieldSet& set, double period);

struct FieldCompileOptions {
  // Fits to take over: a painted field whose fit inputs (painted_fit_equal) match one of these
  // takes its fit instead of fitting again, the same bits a new fit would give (the editor
  // re-fits only when arrows change, not when the strength or the physics do).
  const FieldSet* reuse = nullptr;
  // A set flag stops a fit in progress: compile_fields fails with "cancelled".
  const std::atomic<bool>* cancel = nullptr;
};
// True if two painted fields give the same fit: the same arrows, fit method and its settings
// (MLP iterations and seed, RBF radius) and region (it weighs the MLP bake's check).
bool painted_fit_equal(const FieldSpec& a, const FieldSpec& b);
// True if compiling `specs` fits a painted field that `reuse` (may be null) has no fit for.
bool needs_fitting(const std::vector<FieldSpec>& specs, const FieldSet* reuse);

// Validates and fits. Errors name the field by index ("fields/2: ...").
Result<FieldSet> compile_fields(const std::vector<FieldSpec>& specs, const FieldCompileOptions& options = {});

}  // namespace cine

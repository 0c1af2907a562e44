#include "cine/project/model_update.h"

#include "cine/physics/force_sums.h"

namespace cine {

bool needs_rebuild(const Project& built, const Project& wanted) {
  const nlohmann::json a = project_to_json(built), b = project_to_json(wanted);
  for (const char* key : {"scene", "clustering", "graph", "anchors", "anchor_mask", "pinned_clusters", "posing"}) {
    const bool ha = a.contains(key), hb = b.contains(key);
    if (ha != hb || (ha && a.at(key) != b.at(key))) return true;
  }
  // "auto" chooses the voxel size and sub-steps from the coefficients and fields too.
  if (wanted.model.clustering.voxel_size < 0)
    for (const char* key : {"physics", "fields"}) {
      const bool ha = a.contains(key), hb = b.contains(key);
      if (ha != hb || (ha && a.at(key) != b.at(key))) return true;
    }
  const PhysicsParams &p = built.model.physics, &q = wanted.model.physics;
  return p.mass.density != q.mass.density || p.mass.confidence != q.mass.confidence ||
         p.own_inertia != q.own_inertia || built.model.per_gaussian != wanted.model.per_gaussian;
}

Status update_model(Cinemagraph& c, const std::atomic<bool>* cancel) {
  const ModelInputs& in = c.project.model;
  if (auto st = check_physics_params(in.physics); !st) return fail(c.project_path.filename().string(), ": ", st.message());
  auto fields = compile_fields(in.fields, {&c.model.fields, cancel});
  if (!fields) return fail(c.project_path.filename().string(), ": ", fields.message());
  // What build_physics_model (core/src/physics/sim.cpp) derives from the coefficients and fields.
  PhysicsModel& m = c.model;
  m.params = in.physics;
  if (m.sizing.automatic) m.params.steps_per_frame = m.sizing.steps_per_frame;  // what "auto" chose
  m.fields = std::move(*fields);
  for (size_t k = 0; k < m.cluster_count(); ++k)
    m.influenced[k] = m.fields.touches(m.bodies.com[k], m.bodies.radius[k]) ? 1 : 0;
  set_coefficient_terms(m);
  mark_nonlinear_clusters(m);
  return ok_status();
}

}  // namespace cine

#include "cine/project/model_update.h"

#include <algorithm>

namespace cine {

bool needs_rebuild(const Project& built, const Project& wanted) {
  const nlohmann::json a = project_to_json(built), b = project_to_json(wanted);
  for (const char* key : {"scene", "clustering", "graph", "anchors", "anchor_mask", "pinned_clusters", "posing"}) {
    const bool ha = a.contains(key), hb = b.contains(key);
    if (ha != hb || (ha && a.at(key) != b.at(key))) return true;
  }
  const PhysicsParams &p = built.model.physics, &q = wanted.model.physics;
  return p.mass.density != q.mass.density || p.mass.confidence != q.mass.confidence ||
         p.own_inertia != q.own_inertia || built.model.per_gaussian != wanted.model.per_gaussian;
}

Status update_model(Cinemagraph& c) {
  const ModelInputs& in = c.project.model;
  if (auto st = check_physics_params(in.physics); !st) return fail(c.project_path.filename().string(), ": ", st.message());
  auto fields = compile_fields(in.fields);
  if (!fields) return fail(c.project_path.filename().string(), ": ", fields.message());
  // The same formulas as build_physics_model (core/src/physics/sim.cpp), for the parts that
  // depend only on the coefficients and the fields.
  PhysicsModel& m = c.model;
  m.params = in.physics;
  m.k = in.physics.k();
  m.zeta = in.physics.zeta();
  m.h = in.physics.h();
  for (size_t e = 0; e < m.graph.edges.size(); ++e) {
    const double share = 0.5 * (m.bodies.count[m.graph.edges[e].a] + m.bodies.count[m.graph.edges[e].b]);
    m.edge_k[e] = in.physics.graph_elastic ? in.physics.graph_scale * m.k * share : 0.0;
    m.edge_zeta[e] = in.physics.graph_damping ? in.physics.graph_scale * m.zeta * share : 0.0;
  }
  m.fields = std::move(*fields);
  const size_t K = m.cluster_count();
  for (size_t k = 0; k < K; ++k) m.influenced[k] = m.fields.touches(m.bodies.com[k], m.bodies.radius[k]) ? 1 : 0;
  const double k_rest = m.params.rest_elastic ? m.k : 0.0;
  double es = 0;
  for (size_t k = 0; k < K; ++k)
    es += 0.5 * (k_rest * m.bodies.count[k] * m.extent * m.extent +
                 m.bodies.mass[k] * (m.extent / m.params.dt) * (m.extent / m.params.dt));
  m.energy_scale = std::max(es, 1e-300);
  return ok_status();
}

}  // namespace cine

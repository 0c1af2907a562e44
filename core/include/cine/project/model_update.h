#pragma once
// Re-tuning a built cinemagraph without rebuilding it: the editor's live preview changes physics
// coefficients, fields and the loop far more often than masses, clusters or the graph, and
// clustering is the slow part of build_model. update_model gives the model build_model would give
// for the same project (tests/core/project/model_update_test.cpp compares the loops bit for bit).
#include "cine/project/cinemagraph.h"

namespace cine {

// True if going from the project `built` was built from to `wanted` needs build_model: a change
// of scene, masses (density, confidence, own inertia), clustering, graph, anchors (regions or the mask), pins or posing.
bool needs_rebuild(const Project& built, const Project& wanted);

// Brings c.model up to c.project where needs_rebuild is false: physics coefficients and switches,
// the graph springs' stiffness and damping, the fields and the clusters they reach, the runaway
// bound. A painted field whose arrows and fit settings did not change keeps its fit (it is not
// fitted again); a set `cancel` flag stops a fit in progress (an error ending in "cancelled").
// Errors (a bad parameter, a field that does not compile) leave c unchanged.
Status update_model(Cinemagraph& c, const std::atomic<bool>* cancel = nullptr);

}  // namespace cine

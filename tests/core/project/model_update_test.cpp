// update_model (cine/project/model_update.h) must give the model build_model gives: the loops of an
// updated and a rebuilt cinemagraph are bit-identical for every kind of change it accepts, and
// needs_rebuild sends every change it cannot make to build_model.
#include "cine/project/model_update.h"

#include <gtest/gtest.h>

#include <functional>

#include "core/physics/physics_scenes.h"

namespace {

cine::Cinemagraph small_cinemagraph() {
  cine::Cinemagraph c;
  c.project_path = "small.cine.json";
  c.scene = cine::test::blob_scene(500, 3, {-0.5f, -0.5f, 0.f}, {0.5f, 0.5f, 1.f});
  c.project.model.clustering.voxel_size = 0.25;
  c.project.model.fields = {cine::FieldSpec{}};
  c.project.model.fields[0].strength = 0.01;
  c.project.loop.frames = 8;
  return c;
}

uint64_t rebuilt_hash(cine::Cinemagraph c) {
  EXPECT_TRUE(cine::build_model(c));
  EXPECT_TRUE(cine::simulate(c));
  return cine::trajectory_hash(c.loop);
}

TEST(ModelUpdate, UpdatedModelSimulatesLikeARebuiltOne) {
  cine::Cinemagraph base = small_cinemagraph();
  ASSERT_TRUE(cine::build_model(base));
  const std::vector<std::pair<const char*, std::function<void(cine::Project&)>>> changes = {
      {"C_k", [](cine::Project& p) { p.model.physics.C_k = 0.05; }},
      {"C_zeta and dt", [](cine::Project& p) { p.model.physics.C_zeta = 0.003, p.model.physics.dt = 0.05; }},
      {"absolute k", [](cine::Project& p) { p.model.physics.stiffness = 0.2, p.model.physics.damping = 0.02; }},
      {"graph springs off", [](cine::Project& p) { p.model.physics.graph_elastic = false; }},
      {"integrator", [](cine::Project& p) { p.model.physics.integrator = cine::Integrator::semi_implicit_euler; }},
      {"a field in a region", [](cine::Project& p) {
         cine::FieldSpec f;
         f.type = cine::FieldType::spiral;
         f.strength = 0.02;
         f.region.global = false;
         f.region.center = cine::Vec3d(0.3, 0.3, 0.8);
         f.region.radius = 0.2;
         p.model.fields.push_back(f);
       }},
      {"loop length", [](cine::Project& p) { p.loop.frames = 6; }},
  };
  for (const auto& [name, change] : changes) {
    cine::Cinemagraph wanted = small_cinemagraph();
    change(wanted.project);
    ASSERT_FALSE(cine::needs_rebuild(base.project, wanted.project)) << name;
    cine::Cinemagraph updated = base;
    updated.project = wanted.project;
    ASSERT_TRUE(cine::update_model(updated)) << name;
    ASSERT_TRUE(cine::simulate(updated)) << name;
    EXPECT_EQ(cine::trajectory_hash(updated.loop), rebuilt_hash(wanted)) << name;
  }
}

TEST(ModelUpdate, MassClusterGraphAnchorAndPosingChangesNeedARebuild) {
  const cine::Project base = small_cinemagraph().project;
  const std::vector<std::function<void(cine::Project&)>> changes = {
      [](cine::Project& p) { p.model.physics.mass.density = 10; },
      [](cine::Project& p) { p.model.physics.mass.confidence = 0.9; },
      [](cine::Project& p) { p.model.physics.own_inertia = false; },
      [](cine::Project& p) { p.model.clustering.voxel_size = 0.1; },
      [](cine::Project& p) { p.model.graph.k = 4; },
      [](cine::Project& p) { p.model.anchors.push_back({}); },
      [](cine::Project& p) { p.posing.mode = cine::PosingMode::skinned; },
      [](cine::Project& p) { p.scene = "other.ply"; },
  };
  for (size_t i = 0; i < changes.size(); ++i) {
    cine::Project p = base;
    changes[i](p);
    EXPECT_TRUE(cine::needs_rebuild(base, p)) << "change " << i;
  }
}

TEST(ModelUpdate, ABadParameterLeavesTheModelAsItWas) {
  cine::Cinemagraph c = small_cinemagraph();
  ASSERT_TRUE(cine::build_model(c));
  const double k = c.model.k;
  c.project.model.physics.dt = -1;
  auto st = cine::update_model(c);
  ASSERT_FALSE(st);
  EXPECT_NE(st.message().find("small.cine.json"), std::string::npos) << st.message();
  EXPECT_EQ(c.model.k, k);
}

}  // namespace

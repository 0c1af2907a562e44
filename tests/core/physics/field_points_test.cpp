// eval_fields_at_points (a noise field through a box of its lattice) against FieldSet::eval per
// point: the same bits for every noise kind, inside and at the edge of a region, with other fields.
#include <gtest/gtest.h>

#include <cstring>

#include "cine/physics/field_points.h"
#include "cine/rng.h"

namespace {

using cine::Vec3d;

bool same_bits(const Vec3d& a, const Vec3d& b) { return std::memcmp(a.data(), b.data(), sizeof(double) * 3) == 0; }

// Points of a cluster-sized blob (spanning a few noise cells), some beyond the region.
std::vector<Vec3d> blob(uint64_t seed, const Vec3d& center, double size, size_t n) {
  cine::Rng rng(seed);
  std::vector<Vec3d> p(n);
  for (auto& q : p) q = center + size * Vec3d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
  return p;
}

TEST(FieldPoints, NoiseThroughALatticeBoxGivesTheSameBitsAsPointByPoint) {
  size_t cases = 0;
  for (auto dist : {cine::NoiseDistribution::uniform, cine::NoiseDistribution::gaussian})
    for (bool coherent : {true, false})
      for (double period : {0.0, 2.4}) {
        cine::FieldSpec noise;
        noise.type = cine::FieldType::noise;
        noise.distribution = dist;
        noise.temporally_coherent = coherent;
        noise.period = period;
        noise.frequency = 1.25;
        noise.strength = 0.3;
        noise.noise_scale = 0.04;
        noise.seed = 7;
        noise.region.global = false;  // the blob's far side lies beyond the falloff
        noise.region.center = Vec3d(0.1, 0, 0);
        noise.region.radius = 0.05;
        noise.region.falloff = 0.05;
        cine::FieldSpec wind;
        wind.type = cine::FieldType::wind;
        wind.gust = 0.5;
        wind.strength = 0.02;
        for (const auto& specs : {std::vector<cine::FieldSpec>{noise}, {wind, noise, noise}}) {
          auto set = cine::compile_fields(specs);
          ASSERT_TRUE(set) << set.message();
          for (double size : {0.05, 0.12}) {  // a few cells, and beyond
            const auto p = blob(11, Vec3d(0.12, -0.03, 0.02), size, 300);
            for (double t : {0.0, 0.37, 2.9}) {
              std::vector<Vec3d> out(p.size());
              cine::eval_fields_at_points(*set, p.data(), p.size(), t, out.data());
              size_t zero = 0;
              for (size_t i = 0; i < p.size(); ++i) {
                const Vec3d want = set->eval(p[i], t);
                ASSERT_TRUE(same_bits(out[i], want)) << i << ": " << out[i].transpose() << " vs " << want.transpose();
                zero += want.isZero(0);
              }
              if (specs.size() == 1) {
                EXPECT_GT(zero, 0u);             // points beyond the region
                EXPECT_LT(zero, p.size() - 30);  // and many inside
              }
              ++cases;
            }
          }
        }
      }
  EXPECT_EQ(cases, 2u * 2 * 2 * 2 * 2 * 3);
}

}  // namespace

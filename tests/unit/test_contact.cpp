#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact.hpp"
#include "dem/params.hpp"
#include "helpers.hpp"

using namespace vb;

// PHYSICS.md §2 table: γ and t_c per pair type at k = 1e6 N/m.
TEST(Contact, DampingAndContactTimeMatchThePhysicsTable) {
  struct Row {
    double m_eff, g09, g07, tc09;
  };
  const Row rows[] = {{1.5e-3, 2.596, 8.738, 121.7e-6},
                      {2.7e-3, 3.483, 11.72, 163.3e-6},
                      {13.5e-3, 7.789, 26.21, 365.2e-6},
                      {3e-3, 3.672, 12.36, 172.2e-6},
                      {27e-3, 11.02, 37.07, 516.5e-6}};
  for (const auto& r : rows) {
    const double g9 = dem::damping_for_restitution(0.9, r.m_eff, 1e6);
    EXPECT_NEAR(g9, r.g09, 5e-4 * r.g09);
    EXPECT_NEAR(dem::damping_for_restitution(0.7, r.m_eff, 1e6), r.g07, 5e-4 * r.g07);
    EXPECT_NEAR(dem::contact_time(g9, r.m_eff, 1e6), r.tc09, 5e-4 * r.tc09);
  }
}

TEST(Contact, RestitutionRoundTrips) {
  for (double e : {0.3, 0.7, 0.9, 0.99}) {
    const double g = dem::damping_for_restitution(e, 2e-3, 1e6);
    EXPECT_NEAR(dem::restitution_for_damping(g, 2e-3, 1e6), e, 1e-12);
  }
  EXPECT_TRUE(dem::overdamped(dem::critical_damping(1e-3, 1e6), 1e-3, 1e6));
  EXPECT_FALSE(std::isfinite(dem::contact_time(1e3, 1e-3, 1e6)));
}

TEST(Contact, ImpactOverlapUndampedLimit) {
  // e = 1: δ_max = v √(m/k).
  EXPECT_NEAR(dem::impact_max_overlap(0.5, 0.0, 1.5e-3, 1e6), 0.5 * std::sqrt(1.5e-3 / 1e6), 1e-15);
}

TEST(Contact, NormalForceUnclippedByDefault) {
  EXPECT_DOUBLE_EQ(dem::normal_force(1e-6, 2.0, 1e6, 3.0, false), 1.0 - 6.0);
  EXPECT_DOUBLE_EQ(dem::normal_force(1e-6, 2.0, 1e6, 3.0, true), 0.0);
}

TEST(TimeStep, SlicesFallOnSteps) {
  const double T = 1.0 / 30;
  const auto m = dem::steps_per_slice_for(T, 20, 121.7e-6 / 50);
  EXPECT_EQ(m, 685);
  EXPECT_LE(T / 20 / m, 121.7e-6 / 50);
  EXPECT_GT(T / 20 / (m - 1), 121.7e-6 / 50);
}

TEST(TimeStep, DefaultSceneUsesShortestPair) {
  const auto p = test::make_params("");
  EXPECT_EQ(p.steps_per_slice, 685);
  EXPECT_NEAR(p.pair_of(0, 0).contact_time / p.dt, 50.0, 0.1);
  EXPECT_NEAR(p.amplitude, 0.994e-3, 1e-6);
  EXPECT_NEAR(p.species[1].mass, 0.027, 1e-12);
}

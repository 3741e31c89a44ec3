// PHYSICS.md §5.1: a binary collision reproduces e and t_c of the closed form for every pair type.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/rng.hpp"
#include "helpers.hpp"

using namespace vb;

namespace {

struct Outcome {
  double restitution, contact_time, energy_ratio, max_overlap_ratio;
};

const char* kSpecies[2] = {"host", "intruder"};

// One head-on collision at approach speed v (m/s) along a random direction; the starting gap is offset by a
// random fraction of one step's travel, so that contact begins at a random phase of the step grid.
Outcome collide(int pair_type, double e, double v, Rng& rng, double tc_over_dt = 50,
                const char* integrator = "velocity_verlet") {
  const bool floor = pair_type >= 3;
  const int sa = (pair_type == 2 || pair_type == 4) ? 1 : 0;
  const int sb = pair_type == 1 || pair_type == 2 ? 1 : 0;
  const double ra = sa ? 0.003 : 0.001, rb = sb ? 0.003 : 0.001;
  const double th = rng.uniform(0, 2 * M_PI);
  auto scene_text = [&](double gap) {
    std::ostringstream t;
    t.precision(17);
    t << "[drive]\nenabled = false\ngravity = 0\n[contact]\nrestitution = " << e
      << "\n[run]\ntc_over_dt = " << tc_over_dt << "\nmax_overlap = 0.5\nintegrator = \"" << integrator
      << "\"\n";
    if (floor) {
      t << "[[particle]]\nspecies = \"" << kSpecies[sa] << "\"\nx = 0.1\nz = " << ra + gap << "\nvz = " << -v
        << "\n";
    } else {
      const double cx = 0.1, cz = 0.05, d = ra + rb + gap;
      const double nx = std::cos(th), nz = std::sin(th);
      t << "[[particle]]\nspecies = \"" << kSpecies[sa] << "\"\nx = " << cx + 0.5 * d * nx
        << "\nz = " << cz + 0.5 * d * nz << "\nvx = " << -0.5 * v * nx << "\nvz = " << -0.5 * v * nz << "\n";
      t << "[[particle]]\nspecies = \"" << kSpecies[sb] << "\"\nx = " << cx - 0.5 * d * nx
        << "\nz = " << cz - 0.5 * d * nz << "\nvx = " << 0.5 * v * nx << "\nvz = " << 0.5 * v * nz << "\n";
    }
    return t.str();
  };
  // dt depends on the pair types present, not on positions: read it from the same scene.
  const double dt = test::make_params(scene_text(0.0002)).dt;
  const std::string text = scene_text(0.0002 + rng.uniform() * v * dt);
  dem::World w = test::make_world(text);
  const auto& p = w.particles();
  auto rel = [&](double& gap_now, double& vn) {
    if (floor) {
      gap_now = p.z[0] - p.radius[0];
      vn = p.vz[0];
      return;
    }
    const double dx = p.x[0] - p.x[1], dz = p.z[0] - p.z[1], r = std::sqrt(dx * dx + dz * dz);
    gap_now = r - p.radius[0] - p.radius[1];
    vn = ((p.vx[0] - p.vx[1]) * dx + (p.vz[0] - p.vz[1]) * dz) / r;
  };
  double g, vn;
  rel(g, vn);
  const double v_in = vn, e_in = w.energy();
  int in_contact = 0;
  bool touched = false;
  for (int s = 0; s < 100000; ++s) {
    w.step();
    rel(g, vn);
    if (g < 0) {
      ++in_contact;
      touched = true;
    } else if (touched) {
      break;
    }
  }
  return {-vn / v_in, in_contact * w.params().dt, w.energy() / e_in, w.counters().worst_overlap.ratio};
}

double closed_form_tc(int pair_type, double e) {
  const double m[5] = {1.5e-3, 2.7e-3, 13.5e-3, 3e-3, 27e-3};
  const double g = dem::damping_for_restitution(e, m[pair_type], 1e6);
  return dem::contact_time(g, m[pair_type], 1e6);
}

}  // namespace

class BinaryCollision : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(BinaryCollision, RestitutionAndContactTimeMatchClosedForm) {
  const auto [type, e] = GetParam();
  Rng rng(100 + type);
  const int n = 40;
  double e_sum = 0, tc_sum = 0;
  for (int k = 0; k < n; ++k) {
    const Outcome o = collide(type, e, 0.3, rng);
    e_sum += o.restitution;
    tc_sum += o.contact_time;
    EXPECT_NEAR(o.restitution, e, 0.02 * e);  // any single collision: within 2 %
  }
  EXPECT_NEAR(e_sum / n, e, 0.005 * e) << "mean restitution";
  const double tc = closed_form_tc(type, e);
  EXPECT_NEAR(tc_sum / n, tc, 0.005 * tc) << "mean contact time";
}

std::string pair_case_name(const ::testing::TestParamInfo<std::tuple<int, double>>& info) {
  static const char* names[5] = {"HostHost", "HostIntruder", "IntruderIntruder", "HostFloor",
                                 "IntruderFloor"};
  return std::string(names[std::get<0>(info.param)]) + (std::get<1>(info.param) > 0.8 ? "_e09" : "_e07");
}

INSTANTIATE_TEST_SUITE_P(AllPairTypes, BinaryCollision,
                         ::testing::Combine(::testing::Range(0, 5), ::testing::Values(0.9, 0.7)),
                         pair_case_name);

// e = 1: the undamped contact returns all the energy. Velocity Verlet conserves a shadow energy, so what is
// left after the contact differs from the start only by O((ω dt)²) boundary terms: below 1e-3 at t_c/dt = 50.
TEST(BinaryCollision, ElasticConservesEnergy) {
  Rng rng(5);
  for (int type = 0; type < 5; ++type) {
    double worst = 0;
    for (int k = 0; k < 20; ++k)
      worst = std::max(worst, std::fabs(collide(type, 1.0, 0.3, rng).energy_ratio - 1));
    EXPECT_LT(worst, 1e-3) << "pair type " << type;
  }
}

TEST(BinaryCollision, LargestOverlapMatchesImpactFormula) {
  Rng rng(9);
  const Outcome o = collide(0, 0.9, 0.5, rng);
  const double g = dem::damping_for_restitution(0.9, 1.5e-3, 1e6);
  EXPECT_NEAR(o.max_overlap_ratio, dem::impact_max_overlap(0.5, g, 1.5e-3, 1e6) / 0.002,
              0.01 * o.max_overlap_ratio);
}

// Gear's predictor–corrector (the accuracy study's alternative): at t_c/dt = 50 its mean restitution error is
// larger than velocity Verlet's (contact onset is not smooth) but within 1 %, and its contact time within 0.5
// %.
TEST(BinaryCollision, Gear5PredictorCorrector) {
  Rng rng(77);
  const int n = 40;
  for (int type : {0, 3}) {
    double e_sum = 0, tc_sum = 0;
    for (int k = 0; k < n; ++k) {
      const Outcome o = collide(type, 0.9, 0.3, rng, 50, "gear5");
      e_sum += o.restitution;
      tc_sum += o.contact_time;
    }
    EXPECT_NEAR(e_sum / n, 0.9, 0.009) << "pair type " << type;
    const double tc = closed_form_tc(type, 0.9);
    EXPECT_NEAR(tc_sum / n, tc, 0.005 * tc) << "pair type " << type;
  }
}

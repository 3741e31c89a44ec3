// Reference data (LAMMPS style): a tiny system whose accelerations and state after a few hundred steps are
// stored at full precision in tests/data/reference_forces.txt. VB_REGENERATE=1 rewrites the file on purpose.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "helpers.hpp"

using namespace vb;

namespace {
// Hosts and an intruder in contact, one pair across the seam, one host on the floor, drive on.
const char* kScene = R"(
[bed]
width = 0.02
[drive]
gamma = 3.6
[contact]
restitution_host_intruder = 0.7
[[particle]]
x = 0.0005
z = 0.0009999
vx = 0.1
[[particle]]
x = 0.0184
z = 0.0012
vx = 0.3
vz = -0.2
[[particle]]
species = "intruder"
x = 0.006
z = 0.0035
vx = -0.3
[[particle]]
x = 0.0019
z = 0.0036
vx = 0.4
[[particle]]
x = 0.0095
z = 0.00001
vz = 0.05
)";

std::string dump(const dem::World& w) {
  std::ostringstream o;
  const auto& p = w.particles();
  for (int i = 0; i < p.size(); ++i) {
    char line[256];
    std::snprintf(line, sizeof line, "%d %a %a %a %a %a %a\n", i, p.x[i], p.z[i], p.vx[i], p.vz[i], p.ax[i], p.az[i]);
    o << line;
  }
  return o.str();
}
}  // namespace

TEST(ReferenceForces, TinySystemMatchesStoredValues) {
  dem::World w = test::make_world(kScene);
  w.start_drive();
  std::string now = "# initial\n" + dump(w);
  for (int s = 0; s < 400; ++s) w.step();
  now += "# after 400 steps\n" + dump(w);
  const std::string path = std::string(VB_TEST_DATA) + "/reference_forces.txt";
  if (std::getenv("VB_REGENERATE")) {
    std::ofstream(path) << now;
    GTEST_SKIP() << "regenerated " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing " << path << ": run with VB_REGENERATE=1 to create it";
  std::stringstream ref;
  ref << in.rdbuf();
  EXPECT_EQ(now, ref.str()) << "forces or trajectories changed; if on purpose, regenerate with VB_REGENERATE=1";
  EXPECT_GT(w.worst_overlap().ratio, 1e-4) << "the reference system must exercise contacts";
}

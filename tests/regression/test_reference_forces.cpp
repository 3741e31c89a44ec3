// Reference data (LAMMPS style): tiny systems whose accelerations and state at a few steps are stored at full
// precision in tests/data/reference_forces*.txt: a scattering system (pairs that collide and fly apart,
// across the seam too) and a resting pile on the driven floor, whose stored accelerations carry host–host,
// host–intruder, host–floor, intruder–floor and seam contacts. VB_REGENERATE=1 rewrites the files on purpose.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "helpers.hpp"
#include "regenerate.hpp"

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
    std::snprintf(line, sizeof line, "%d %a %a %a %a %a %a\n", i, p.x[i], p.z[i], p.vx[i], p.vz[i], p.ax[i],
                  p.az[i]);
    o << line;
  }
  return o.str();
}
}  // namespace

// Hosts resting on the floor in a little pile, one across the seam from another, an intruder on the floor
// with a host against it; all 1 µm from touching the floor (at −A, where the drive starts) and each other
// (the initial check wants no overlap), so that gravity and the rising floor press them into contact within
// the first steps.
const char* kPile = R"(
[bed]
width = 0.02
[drive]
amplitude = 0.001
[contact]
restitution_host_intruder = 0.7
[[particle]]
x = 0.005
z = 0.000001
[[particle]]
x = 0.007001
z = 0.000001
[[particle]]
x = 0.0060005
z = 0.00173369
[[particle]]
species = "intruder"
x = 0.0125
z = 0.002001
[[particle]]
x = 0.0159653
z = 0.000001
[[particle]]
x = 0.018999
z = 0.000001
[[particle]]
x = 0.001
z = 0.000001
)";

// The dumps of `scene` at the given steps, compared with (or, regenerating, written to) tests/data/`file`.
// Returns the largest |a − (0, −g)| stored: what the contacts contribute.
double compare_dumps(const char* scene, const std::vector<int>& at, const std::string& file) {
  dem::World w = test::make_world(scene);
  w.start_drive();
  std::string now = "# initial\n" + dump(w);
  double contact = 0;
  auto note = [&] {
    const auto& p = w.particles();
    for (int i = 0; i < p.size(); ++i)
      contact = std::max(contact, std::hypot(p.ax[i], p.az[i] + w.params().gravity));
  };
  note();
  int done = 0;
  for (int n : at) {
    for (; done < n; ++done) w.step();
    now += "# after " + std::to_string(n) + " steps\n" + dump(w);
    note();
  }
  const std::string path = std::string(VB_TEST_DATA) + "/" + file;
  if (test::regenerate()) {
    std::ofstream(path) << now;
    std::printf("regenerated %s\n", path.c_str());
    return contact;
  }
  std::ifstream in(path);
  EXPECT_TRUE(in) << "missing " << path << ": run with VB_REGENERATE=1 to create it";
  std::stringstream ref;
  ref << in.rdbuf();
  EXPECT_EQ(now, ref.str())
      << "forces or trajectories changed; if on purpose, regenerate with VB_REGENERATE=1";
  return contact;
}

TEST(ReferenceForces, RestingPileStoresContactForces) {
  const double contact = compare_dumps(kPile, {1, 50, 400, 2000}, "reference_forces_pile.txt");
  // Contact accelerations of the pile are of order k δ / m ≫ g; a stored set without them tests nothing.
  EXPECT_GT(contact, 10.0) << "the stored accelerations carry no contact force";
}

TEST(ReferenceForces, TinySystemMatchesStoredValues) {
  dem::World w = test::make_world(kScene);
  w.start_drive();
  std::string now = "# initial\n" + dump(w);
  for (int s = 0; s < 400; ++s) w.step();
  now += "# after 400 steps\n" + dump(w);
  const std::string path = std::string(VB_TEST_DATA) + "/reference_forces.txt";
  if (test::regenerate()) {
    std::ofstream(path) << now;
    GTEST_SKIP() << "regenerated " << path;
  }
  std::ifstream in(path);
  ASSERT_TRUE(in) << "missing " << path << ": run with VB_REGENERATE=1 to create it";
  std::stringstream ref;
  ref << in.rdbuf();
  EXPECT_EQ(now, ref.str())
      << "forces or trajectories changed; if on purpose, regenerate with VB_REGENERATE=1";
  EXPECT_GT(w.worst_overlap().ratio, 1e-4) << "the reference system must exercise contacts";
}

// Fuzz-style bad input: many malformed scene files (mutations of a valid one, plus hand-written nasties).
// Every one is either accepted or refused with a vb::Error; none crashes, hangs or throws anything else.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"
#include "core/rng.hpp"
#include "scene/load.hpp"
#include "scene/physics.hpp"

using namespace vb;

namespace {
const char* kValid = R"([scene]
name = "fuzz"
[bed]
hosts = 120
width = 0.03
[intruders]
count = 2
positions = [[0.01, 0.01]]
[contact]
stiffness = 1e6
restitution = 0.9
restitution_host_intruder = 0.7
[drive]
frequency = 30
gamma = 3.6
[run]
cycles = 10
seed = 4
)";

// Loads, checks and builds the initial particles; returns "" on success or the Error text.
std::string attempt(const std::string& text) {
  try {
    const auto s = scene::load_scene_text(text, "fuzz.toml");
    scene::check_scene(s);
    if (s.host_count() + s.intruder_count() <= 5000 && s.width < 10) {
      const auto p = scene::make_world_params(s);
      scene::initial_particles(s, p);
    }
    return "";
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_FALSE(what.empty());
    return what;
  }
}
}  // namespace

TEST(Fuzz, HandWrittenMalformedScenes) {
  const std::string cases[] = {"[bed]\nhosts = -5\n",
                               "[bed]\nhosts = 1e300\n",
                               "[bed]\nwidth = nan\n",
                               "[bed]\nwidth = inf\n",
                               "[bed]\nhosts = \"ten\"\n",
                               "[bed]\nhosts = [1, 2]\n",
                               "[bed]\nhosts = {a = 1}\n",
                               "bed = 3\n",
                               "[bed]\n[bed]\n",
                               "[bed\nhosts = 3\n",
                               "[contact]\nrestitution = 0\n",
                               "[contact]\nrestitution = -0.1\n",
                               "[contact]\nstiffness = 0\n",
                               "[drive]\nfrequency = 0\n",
                               "[run]\ntc_over_dt = 0.1\n",
                               "[run]\nseed = -1\n",
                               "[run]\ncycles = 9999999999999999999\n",
                               "[intruders]\npositions = [[1]]\n",
                               "[intruders]\npositions = 3\n",
                               "[[particle]]\nx = 0.1\n",
                               "[[particle]]\nspecies = 1\nx = 0.1\nz = 0.1\n",
                               "[[particle]]\nx = nan\nz = 0.1\n",
                               "[bed]\nhösts = 3\n",
                               "[bedö]\n",
                               "[\"\\u0000\"]\n",
                               "\xff\xfe\x00",
                               "[intruders]\ncount = 3\npositions = "
                               "[[0.1, 0.01], [0.1, 0.01], [0.2, 0.01], [0.3, 0.3]]\n",
                               "[bed]\nhosts = 100\nwidth = 0.001\n",
                               "[drive]\ngamma = 3\namplitude = 0.001\n",
                               "[run]\ncycles = 3\nseconds = 2\n",
                               "[intruders]\ndiameter = 0.001\n",
                               "[bed]\nhost_diameter = 0.5\n"};
  for (const auto& c : cases) {
    const std::string e = attempt(c);
    EXPECT_FALSE(e.empty()) << "accepted: " << c;
  }
}

TEST(Fuzz, MutationsOfAValidScene) {
  ASSERT_EQ(attempt(kValid), "");
  Rng rng(2024);
  const std::string alphabet = "=[]\"'.,-+e0123456789abcxyz \n#{}\x01\xc3\xa9";
  int refused = 0;
  for (int k = 0; k < 3000; ++k) {
    std::string t = kValid;
    const int edits = 1 + static_cast<int>(rng.below(4));
    for (int e = 0; e < edits && !t.empty(); ++e) {
      const auto pos = rng.below(t.size());
      switch (rng.below(4)) {
        case 0:
          t[pos] = alphabet[rng.below(alphabet.size())];
          break;
        case 1:
          t.erase(pos, 1 + rng.below(8));
          break;
        case 2:
          t.insert(pos, 1, alphabet[rng.below(alphabet.size())]);
          break;
        default:
          t.resize(pos);
          break;  // truncated file
      }
    }
    refused += !attempt(t).empty();
  }
  EXPECT_GT(refused, 1000) << "most mutations must be refused";
}

// viewer_fixture DIR: writes the synthetic Fields (synthetic/synthetic.hpp) as a run folder's DIR/fields, so
// the server and browser tests have a run to show without simulating one.
#include <cstdio>
#include <exception>

#include "io/npy.hpp"
#include "synthetic/synthetic.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: viewer_fixture DIR\n");
    return 2;
  }
  try {
    vb::io::write_fields(argv[1], vb::synthetic::synthetic_fields(0.9));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "viewer_fixture: %s\n", e.what());
    return 1;
  }
  return 0;
}

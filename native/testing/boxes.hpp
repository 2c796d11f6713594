#pragma once
// An axis-aligned box as a closed, outward triangle mesh: 8 vertices, 12 faces.
#include "coremorph/types.hpp"

namespace coremorph::test_inputs {

inline TriangleMesh box(double x0, double y0, double z0, double x1, double y1, double z1) {
  TriangleMesh m;
  m.vertices = {{x0, y0, z0}, {x1, y0, z0}, {x1, y1, z0}, {x0, y1, z0},
                {x0, y0, z1}, {x1, y0, z1}, {x1, y1, z1}, {x0, y1, z1}};
  m.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
             {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  return m;
}

}  // namespace coremorph::test_inputs

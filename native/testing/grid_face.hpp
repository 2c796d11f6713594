#pragma once
// A bumpy height-field "face" on an n×n grid over [-1,1]², with UVs from x and y: the test
// and fuzzing input for the composite (callers add the image and landmarks).
#include <cmath>

#include "coremorph/face_composite.hpp"

namespace coremorph::test_inputs {

inline double grid_height(double x, double y, double bump, double shift) {
  return bump * std::exp(-4 * (x * x + y * y)) + shift * x;
}

inline FaceScan grid_face_mesh(int n, double bump, double shift) {
  FaceScan f;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      double x = -1 + 2.0 * i / (n - 1), y = -1 + 2.0 * j / (n - 1);
      f.vertices.push_back({x, y, grid_height(x, y, bump, shift)});
    }
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      int a = j * n + i, b = a + 1, c = a + n, d = c + 1;
      f.faces.push_back({a, b, d});
      f.faces.push_back({a, d, c});
    }
  for (const Tri& t : f.faces) {
    CornerUVs uv;
    for (int k = 0; k < 3; ++k) uv[k] = {(f.vertices[t[k]][0] + 1) / 2, (f.vertices[t[k]][1] + 1) / 2};
    f.corner_uvs.push_back(uv);
  }
  return f;
}

}  // namespace coremorph::test_inputs

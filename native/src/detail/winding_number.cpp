// Winding numbers by summing solid angles: plain arithmetic, kept out of the CGAL translation
// units that use it (mesh_cgal.cpp) so that it compiles in a moment.
#include "detail/winding_number.hpp"

#include <cmath>
#include <cstddef>

#include "detail/parallel.hpp"

namespace coremorph::detail {

double winding_number(const std::vector<CornerTriangle>& triangles, const Vec3& p) {
  const double px = p[0], py = p[1], pz = p[2];
  double sum = 0;
  for (const auto& t : triangles) {
    double a[3] = {t[0] - px, t[1] - py, t[2] - pz}, b[3] = {t[3] - px, t[4] - py, t[5] - pz},
           c[3] = {t[6] - px, t[7] - py, t[8] - pz};
    double la = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), lb = std::sqrt(b[0] * b[0] + b[1] * b[1] + b[2] * b[2]),
           lc = std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    double det = a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
    double ab = a[0] * b[0] + a[1] * b[1] + a[2] * b[2], ac = a[0] * c[0] + a[1] * c[1] + a[2] * c[2],
           bc = b[0] * c[0] + b[1] * c[1] + b[2] * c[2];
    sum += 2 * std::atan2(det, la * lb * lc + ab * lc + ac * lb + bc * la);
  }
  return sum / (4 * M_PI);
}

std::vector<double> winding_numbers(const TriangleMesh& soup, const std::vector<Vec3>& queries) {
  std::vector<CornerTriangle> triangles;
  triangles.reserve(soup.faces.size());
  for (const Tri& f : soup.faces) {
    CornerTriangle t{};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) t[std::size_t(3 * k + c)] = soup.vertices[std::size_t(f[std::size_t(k)])][std::size_t(c)];
    triangles.push_back(t);
  }
  std::vector<double> out(queries.size());
  parallel_for(queries.size(), 16, [&](std::size_t q) { out[q] = winding_number(triangles, queries[q]); });
  return out;
}

}  // namespace coremorph::detail

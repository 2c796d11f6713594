#include "coremorph/point_queries.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "coremorph/errors.hpp"
#include "detail/parallel.hpp"
#include "detail/point_search.hpp"

namespace coremorph {
namespace {

bool finite(const Vec2& p) { return std::isfinite(p.x) && std::isfinite(p.y); }
bool finite(const Vec3& p) { return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]); }

template <class Points>
void check_finite(const Points& pts, const char* what) {
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (!finite(pts[i])) throw InputError(std::string(what) + ": point " + std::to_string(i) + " is not finite");
}

// The counter-clockwise rotation of t that starts at its smallest index.
Tri canonical(Tri t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

// One row of the exact distance transform (Felzenszwalb and Huttenlocher's lower envelope of
// parabolas): for every x, the column c minimising (x − c)² + f[c]; f is +inf where a column
// has no set pixel. A short scan of our own: OpenCV's labelled distanceTransform is only the
// 5×5-mask approximation, and this is exact.
void envelope_row(const std::vector<double>& f, std::vector<int>& best) {
  const int n = int(f.size());
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<double> z(std::size_t(n) + 1);
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (!std::isfinite(f[std::size_t(q)])) continue;
    double s = -std::numeric_limits<double>::infinity();
    while (k >= 0) {
      const int p = v[std::size_t(k)];
      s = ((f[std::size_t(q)] + double(q) * q) - (f[std::size_t(p)] + double(p) * p)) / (2.0 * (q - p));
      if (s > z[std::size_t(k)]) break;
      --k;
    }
    ++k;
    v[std::size_t(k)] = q;
    z[std::size_t(k)] = k == 0 ? -std::numeric_limits<double>::infinity() : s;
    z[std::size_t(k) + 1] = std::numeric_limits<double>::infinity();
  }
  int j = 0;
  for (int x = 0; x < n; ++x) {
    while (z[std::size_t(j) + 1] < x) ++j;
    best[std::size_t(x)] = v[std::size_t(j)];
  }
}

}  // namespace

std::vector<Tri> delaunay_triangles(const std::vector<Vec2>& points) {
  if (points.size() < 3) throw InputError("Delaunay triangles need at least 3 points, got " + std::to_string(points.size()));
  check_finite(points, "Delaunay triangles");
  std::vector<Tri> out = detail::delaunay_faces(points);
  if (out.empty()) throw InputError("Delaunay triangles: the " + std::to_string(points.size()) + " points lie on one line");
  for (Tri& t : out) t = canonical(t);
  std::sort(out.begin(), out.end());
  return out;
}

Neighbours nearest_neighbours(const std::vector<Vec3>& sites, const std::vector<Vec3>& queries, int k) {
  if (sites.empty()) throw InputError("nearest neighbours: no sites");
  if (k < 1 || std::size_t(k) > sites.size())
    throw InputError("nearest neighbours: k = " + std::to_string(k) + " must be between 1 and the " +
                     std::to_string(sites.size()) + " sites");
  check_finite(sites, "nearest neighbours: sites");
  check_finite(queries, "nearest neighbours: queries");
  return detail::k_nearest(sites, queries, k);
}

std::vector<std::int64_t> nearest_set_pixels(const std::vector<std::uint8_t>& mask, int width, int height) {
  if (width < 1 || height < 1 || mask.size() != std::size_t(width) * std::size_t(height))
    throw InputError("nearest set pixels: the mask must hold height × width = " + std::to_string(height) + " × " +
                     std::to_string(width) + " values, got " + std::to_string(mask.size()));
  if (std::none_of(mask.begin(), mask.end(), [](std::uint8_t m) { return m != 0; }))
    throw InputError("nearest set pixels: no pixel of the mask is set");
  const std::size_t W = std::size_t(width), H = std::size_t(height);
  // Per column: the row of the nearest set pixel above or below (-1: none in the column).
  std::vector<int> row(W * H, -1);
  detail::parallel_for(W, 16, [&](std::size_t x) {
    int last = -1;
    for (std::size_t y = 0; y < H; ++y) {
      if (mask[y * W + x]) last = int(y);
      row[y * W + x] = last;
    }
    last = -1;
    for (std::size_t y = H; y-- > 0;) {
      if (mask[y * W + x]) last = int(y);
      int& r = row[y * W + x];
      if (last >= 0 && (r < 0 || last - int(y) < int(y) - r)) r = last;
    }
  });
  std::vector<std::int64_t> out(W * H);
  detail::parallel_for(H, 4, [&](std::size_t y) {
    std::vector<double> f(W);
    for (std::size_t x = 0; x < W; ++x) {
      const int r = row[y * W + x];
      f[x] = r < 0 ? std::numeric_limits<double>::infinity() : double(r - int(y)) * double(r - int(y));
    }
    std::vector<int> best(W);
    envelope_row(f, best);
    for (std::size_t x = 0; x < W; ++x) {
      const std::size_t c = std::size_t(best[x]);
      out[y * W + x] = std::int64_t(std::size_t(row[y * W + c]) * W + c);
    }
  });
  return out;
}

}  // namespace coremorph

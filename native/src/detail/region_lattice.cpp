// The lattice inside region growth's parts (region_lattice.hpp).
#include "detail/region_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <utility>

namespace coremorph::detail {
namespace {

// Where the rows y_j = y0 + j·dy (j < rows) cross a region's contours: x and the winding's
// change across it (upward edges +1), sorted by x, per row. The crossing rule is
// ContourWinding's: (a.y > y) != (b.y > y). Each edge is put in the rows it spans.
class RowCrossings {
 public:
  RowCrossings(const Region& r, double y0, double dy, int rows) : start_(std::size_t(rows) + 1, 0) {
    auto span = [&](Vec2 a, Vec2 b) {  // the rows j with min ≤ y_j < max
      const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
      const int first = std::max(0, int(std::ceil((lo - y0) / dy)) - 1), last = std::min(rows, int(std::ceil((hi - y0) / dy)) + 1);
      return std::pair{first, last};
    };
    for (int pass = 0; pass < 2; ++pass) {
      for (const auto& c : r)
        for (std::size_t i = 0, n = c.size(); i < n; ++i) {
          const Vec2 a = c[i], b = c[(i + 1) % n];
          if (a.y == b.y) continue;
          const auto [first, last] = span(a, b);
          for (int j = first; j < last; ++j) {
            const double y = y0 + j * dy;
            if ((a.y > y) == (b.y > y)) continue;
            if (pass == 0) ++start_[std::size_t(j) + 1];
            else items_[std::size_t(fill_[std::size_t(j)]++)] = {a.x + (y - a.y) * (b.x - a.x) / (b.y - a.y), b.y > a.y ? 1 : -1};
          }
        }
      if (pass == 0) {
        for (std::size_t j = 1; j < start_.size(); ++j) start_[j] += start_[j - 1];
        items_.resize(std::size_t(start_.back()));
        fill_.assign(start_.begin(), start_.end() - 1);
      }
    }
    for (int j = 0; j < rows; ++j) std::sort(items_.begin() + start_[std::size_t(j)], items_.begin() + start_[std::size_t(j) + 1]);
  }
  const std::pair<double, int>* begin(int j) const { return items_.data() + start_[std::size_t(j)]; }
  const std::pair<double, int>* end(int j) const { return items_.data() + start_[std::size_t(j) + 1]; }

 private:
  std::vector<std::ptrdiff_t> start_, fill_;
  std::vector<std::pair<double, int>> items_;
};

// Segments bucketed in a uniform grid of cells of side h, to find the contours near a point.
class SegmentCells {
 public:
  SegmentCells(const Region& A, const Region& B, Vec2 lo, int cx, int cy, double h) : lo_(lo), cx_(cx), cy_(cy), h_(h) {
    std::vector<int> count(std::size_t(cx) * std::size_t(cy) + 1, 0);
    for (int pass = 0; pass < 2; ++pass) {
      for (const Region* r : {&A, &B})
        for (const auto& c : *r)
          for (std::size_t i = 0, n = c.size(); i < n; ++i) {
            const Vec2 a = c[i], b = c[(i + 1) % n];
            for (int y = cell(std::min(a.y, b.y), lo.y, cy); y <= cell(std::max(a.y, b.y), lo.y, cy); ++y)
              for (int x = cell(std::min(a.x, b.x), lo.x, cx); x <= cell(std::max(a.x, b.x), lo.x, cx); ++x) {
                const std::size_t k = std::size_t(y) * std::size_t(cx) + std::size_t(x);
                if (pass == 0) ++count[k + 1];
                else items_[std::size_t(count[k]++)] = {a, b};
              }
          }
      if (pass == 0) {
        for (std::size_t k = 1; k < count.size(); ++k) count[k] += count[k - 1];
        start_ = count;
        items_.resize(std::size_t(count.back()));
      }
    }
  }
  // Whether a segment passes within r (≤ h) of p.
  bool near(Vec2 p, double r) const {
    const int x0 = cell(p.x, lo_.x, cx_), y0 = cell(p.y, lo_.y, cy_);
    for (int y = std::max(0, y0 - 1); y <= std::min(cy_ - 1, y0 + 1); ++y)
      for (int x = std::max(0, x0 - 1); x <= std::min(cx_ - 1, x0 + 1); ++x) {
        const std::size_t k = std::size_t(y) * std::size_t(cx_) + std::size_t(x);
        for (int i = start_[k]; i < start_[k + 1]; ++i) {
          const auto& [a, b] = items_[std::size_t(i)];
          const Vec2 d = b - a;
          const double len2 = dot(d, d);
          const double u = len2 > 0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
          const Vec2 e = p - lerp(a, b, u);
          if (dot(e, e) < r * r) return true;
        }
      }
    return false;
  }

 private:
  int cell(double v, double lo, int n) const { return std::clamp(int((v - lo) / h_), 0, n - 1); }
  Vec2 lo_;
  int cx_, cy_;
  double h_;
  std::vector<int> start_;
  std::vector<std::pair<Vec2, Vec2>> items_;
};

}  // namespace

// Each row is classified by walking its crossings with the contours.
std::vector<Vec2> part_lattice(const Region& A, const Region& B, FillRule fa, FillRule fb, double h) {
  double lo_x = INFINITY, hi_x = -INFINITY, lo_y = INFINITY, hi_y = -INFINITY;
  for (const Region* r : {&A, &B})
    for (const auto& c : *r)
      for (Vec2 p : c) lo_x = std::min(lo_x, p.x), hi_x = std::max(hi_x, p.x), lo_y = std::min(lo_y, p.y), hi_y = std::max(hi_y, p.y);
  const double nx = std::ceil((hi_x - lo_x) / h) + 1, ny = std::ceil((hi_y - lo_y) / h) + 1;
  if (!(nx * ny < 4e7)) return {};  // an edge bound far below the size: boundary points only
  const SegmentCells cells(A, B, {lo_x, lo_y}, int(nx), int(ny), h);
  std::vector<Vec2> out;
  const double row = h * std::sqrt(3.0) / 2, y0 = lo_y + 0.5 * row;
  const int rows = std::max(0, int(std::ceil((hi_y - y0) / row)));
  const RowCrossings rows_a(A, y0, row, rows), rows_b(B, y0, row, rows);
  for (int j = 0; j < rows; ++j) {
    const double y = y0 + j * row;
    const auto *ca = rows_a.begin(j), *cb = rows_b.begin(j);
    int wa = 0, wb = 0;  // the windings left of the point: minus the changes passed
    for (int i = 0; lo_x + (i + 0.25 + 0.5 * (j % 2)) * h < hi_x; ++i) {
      const Vec2 p{lo_x + (i + 0.25 + 0.5 * (j % 2)) * h, y};
      for (; ca != rows_a.end(j) && ca->first < p.x; ++ca) wa -= ca->second;
      for (; cb != rows_b.end(j) && cb->first < p.x; ++cb) wb -= cb->second;
      if (filled(wa, fa) != filled(wb, fb) && !cells.near(p, 0.45 * h)) out.push_back(p);
    }
  }
  return out;
}


}  // namespace coremorph::detail

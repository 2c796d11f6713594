// The line that cuts region growth's triangulation in two (region_cut.hpp).
#include "detail/region_cut.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "detail/region_lattice.hpp"

namespace coremorph::detail {
namespace {

constexpr std::size_t kMinPoints = 300;
constexpr std::size_t kCandidates = 16;

bool crosses(Vec2 a, Vec2 b, double x) { return (a.x < x) != (b.x < x); }

// Where segment a b crosses the line, from its left end whichever way it runs.
CutCrossing crossing(Vec2 a, Vec2 b, double x) {
  const Vec2 p = a.x < b.x ? a : b, q = a.x < b.x ? b : a;
  const double y = std::clamp(p.y + (x - p.x) * (q.y - p.y) / (q.x - p.x), std::min(p.y, q.y), std::max(p.y, q.y));
  return {y, b.x > a.x ? 1 : -1};
}

// The crossings of r's contours with each line xs[k] (sorted), per line.
void add_crossings(const Region& r, const std::vector<double>& xs, std::vector<std::vector<CutCrossing>>& out) {
  for (const auto& c : r)
    for (std::size_t i = 0, n = c.size(); i < n; ++i) {
      const Vec2 a = c[i], b = c[(i + 1) % n];
      const auto first = std::upper_bound(xs.begin(), xs.end(), std::min(a.x, b.x));
      for (auto x = first; x != xs.end() && *x < std::max(a.x, b.x); ++x)
        if (crosses(a, b, *x)) out[std::size_t(x - xs.begin())].push_back(crossing(a, b, *x));
    }
}

void sort_by_height(std::vector<CutCrossing>& c) {
  std::sort(c.begin(), c.end(), [](const CutCrossing& p, const CutCrossing& q) { return p.y < q.y; });
}

// The length of the line inside exactly one of A and B, from its crossings with both.
double length_in_parts(std::vector<CutCrossing> a, std::vector<CutCrossing> b, FillRule fill_a, FillRule fill_b) {
  sort_by_height(a), sort_by_height(b);
  double length = 0, last = 0;
  int wa = 0, wb = 0;
  for (std::size_t i = 0, j = 0; i < a.size() || j < b.size();) {
    const bool from_a = j == b.size() || (i < a.size() && a[i].y <= b[j].y);
    const CutCrossing& e = from_a ? a[i++] : b[j++];
    if (filled(wa, fill_a) != filled(wb, fill_b)) length += e.y - last;
    (from_a ? wa : wb) += e.turn, last = e.y;
  }
  return length;
}

}  // namespace

bool cut_pays(const Region& A, const Region& B) {
  std::size_t points = 0;
  for (const Region* r : {&A, &B})
    for (const auto& c : *r) points += c.size();
  return points >= kMinPoints;
}

std::optional<RegionCut> find_cut(const Region& A, FillRule fill_a, const Region& B, FillRule fill_b, double h) {
  if (!cut_pays(A, B)) return std::nullopt;
  std::vector<double> xs;
  double low = INFINITY, high = -INFINITY;
  for (const Region* r : {&A, &B})
    for (const auto& c : *r)
      for (Vec2 p : c) xs.push_back(p.x), low = std::min(low, p.y), high = std::max(high, p.y);
  std::sort(xs.begin(), xs.end());
  // Candidates between neighbouring distinct x, at ranks spread over the middle 30 % of the points.
  std::vector<double> lines;
  for (std::size_t k = 0; k < kCandidates; ++k) {
    std::size_t r = xs.size() * (35 + 30 * k / (kCandidates - 1)) / 100;
    while (r + 1 < xs.size() && !(xs[r + 1] > xs[r])) ++r;
    if (r + 1 == xs.size()) continue;
    const double x = 0.5 * (xs[r] + xs[r + 1]);
    if (x > xs[r] && x < xs[r + 1] && (lines.empty() || x > lines.back())) lines.push_back(x);
  }
  if (lines.empty()) return std::nullopt;
  std::vector<std::vector<CutCrossing>> on_a(lines.size()), on_b(lines.size());
  add_crossings(A, lines, on_a), add_crossings(B, lines, on_b);
  // The shortest way through the parts; of equal ones, the most central.
  const double middle = 0.5 * double(lines.size() - 1);
  std::size_t best = 0;
  double best_length = INFINITY;
  for (std::size_t k = 0; k < lines.size(); ++k) {
    const double length = length_in_parts(on_a[k], on_b[k], fill_a, fill_b);
    if (length < best_length || (length == best_length && std::abs(double(k) - middle) < std::abs(double(best) - middle)))
      best = k, best_length = length;
  }
  return RegionCut{lines[best], low - h, high + h};
}

std::vector<CutCrossing> cut_contours(Region& r, const RegionCut& cut) {
  std::vector<CutCrossing> out;
  for (auto& c : r) {
    std::vector<Vec2> cut_c;
    cut_c.reserve(c.size() + 8);
    for (std::size_t i = 0, n = c.size(); i < n; ++i) {
      const Vec2 a = c[i], b = c[(i + 1) % n];
      cut_c.push_back(a);
      if (!crosses(a, b, cut.x)) continue;
      out.push_back(crossing(a, b, cut.x));
      cut_c.push_back({cut.x, out.back().y});
    }
    c = std::move(cut_c);
  }
  return out;
}

std::vector<double> cut_heights(const RegionCut& cut, const std::vector<CutCrossing>& a, const std::vector<CutCrossing>& b,
                                double h) {
  std::vector<double> at;  // the contours' points on the line
  for (const auto* side : {&a, &b})
    for (const CutCrossing& e : *side) at.push_back(e.y);
  std::sort(at.begin(), at.end());
  std::vector<double> out = at;
  const int steps = std::max(1, int(std::ceil((cut.high - cut.low) / h)));
  for (int k = 0; k <= steps; ++k) {
    const double y = k == steps ? cut.high : cut.low + (cut.high - cut.low) * k / steps;
    const auto above = std::lower_bound(at.begin(), at.end(), y);
    const bool near = (above != at.end() && *above - y < 0.45 * h) || (above != at.begin() && y - *(above - 1) < 0.45 * h);
    if (!near) out.push_back(y);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<std::array<int, 2>> cut_windings(const std::vector<double>& heights, std::vector<CutCrossing> a,
                                             std::vector<CutCrossing> b) {
  sort_by_height(a), sort_by_height(b);
  std::vector<std::array<int, 2>> out(heights.empty() ? 0 : heights.size() - 1);
  std::array<int, 2> w{0, 0};
  std::size_t i = 0, j = 0;
  for (std::size_t k = 0; k < out.size(); ++k) {
    // The crossings at or below the piece's lower end have been passed.
    for (; i < a.size() && a[i].y <= heights[k]; ++i) w[0] += a[i].turn;
    for (; j < b.size() && b[j].y <= heights[k]; ++j) w[1] += b[j].turn;
    out[k] = w;
  }
  return out;
}

}  // namespace coremorph::detail

#include "detail/piece_tracks.hpp"

#include <algorithm>
#include <cmath>

namespace coremorph {
namespace {

Vec3 mix(const Vec3& a, const Vec3& b, double u) {
  return {(1 - u) * a[0] + u * b[0], (1 - u) * a[1] + u * b[1], (1 - u) * a[2] + u * b[2]};
}
double dist(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

// Centripetal Catmull–Rom on p1→p2 (Barry–Goldman), neighbours reflected when missing.
Vec3 catmull_rom(Vec3 p0, Vec3 p1, Vec3 p2, Vec3 p3, bool has0, bool has3, double u) {
  double d12 = dist(p1, p2);
  if (d12 <= 0 || u <= 0) return p1;
  if (u >= 1) return p2;
  if (!has0 || dist(p0, p1) <= 1e-14 * d12) p0 = mix(p2, p1, 2.0);
  if (!has3 || dist(p2, p3) <= 1e-14 * d12) p3 = mix(p1, p2, 2.0);
  double t0 = 0, t1 = std::sqrt(dist(p0, p1)), t2 = t1 + std::sqrt(d12), t3 = t2 + std::sqrt(dist(p2, p3));
  double t = t1 + u * (t2 - t1);
  auto m = [](const Vec3& a, const Vec3& b, double ta, double tb, double tt) { return mix(a, b, (tt - ta) / (tb - ta)); };
  Vec3 a1 = m(p0, p1, t0, t1, t), a2 = m(p1, p2, t1, t2, t), a3 = m(p2, p3, t2, t3, t);
  Vec3 b1 = m(a1, a2, t0, t2, t), b2 = m(a2, a3, t1, t3, t);
  return m(b1, b2, t1, t2, t);
}

}  // namespace

void PieceTracks::finalize() {
  const int n = int(pos.size());
  up_.assign(n, 0.0);
  depth_.assign(n, 0);
  // Parents are closer to the root: resolve in order of depth with an explicit stack.
  std::vector<char> done(n, 0);
  std::vector<int> stack;
  for (int v = 0; v < n; ++v) {
    if (mode[v] != kTree) continue;
    for (int w = v; w >= 0 && !done[w]; w = parent[w]) stack.push_back(w);
    while (!stack.empty()) {
      int w = stack.back();
      stack.pop_back();
      int p = parent[w];
      if (p >= 0) up_[w] = up_[p] + dist(pos[w], pos[p]), depth_[w] = depth_[p] + 1;
      done[w] = 1;
    }
  }
  int levels = 1;
  int max_depth = n ? *std::max_element(depth_.begin(), depth_.end()) : 0;
  while ((1 << levels) <= max_depth) ++levels;
  jump_.assign(levels, std::vector<int>(n, -1));
  for (int v = 0; v < n; ++v) jump_[0][v] = mode[v] == kTree ? parent[v] : -1;
  for (int k = 1; k < levels; ++k)
    for (int v = 0; v < n; ++v) {
      int mid = jump_[k - 1][v];
      jump_[k][v] = mid < 0 ? -1 : jump_[k - 1][mid];
    }
}

int PieceTracks::ancestor(int v, int k) const {
  for (int bit = 0; v >= 0 && k > 0; ++bit, k >>= 1)
    if (k & 1) v = bit < int(jump_.size()) ? jump_[bit][v] : -1;
  return v;
}

Vec3 PieceTracks::along_tree(int v, double s, Interpolation interpolation) const {
  // The deepest path vertex w with up(v) - up(w) <= s; the point lies on edge w → parent(w).
  int w = v;
  for (int k = int(jump_.size()) - 1; k >= 0; --k) {
    int a = jump_[k][w];
    if (a >= 0 && up_[v] - up_[a] <= s) w = a;
  }
  int p = parent[w];
  if (p < 0) return pos[w];
  double len = up_[w] - up_[p];
  double u = len > 0 ? std::clamp((s - (up_[v] - up_[w])) / len, 0.0, 1.0) : 1.0;
  if (interpolation == Interpolation::Linear) return mix(pos[w], pos[p], u);
  int before = w == v ? -1 : ancestor(v, depth_[v] - depth_[w] - 1);
  int after = parent[p];
  return catmull_rom(before >= 0 ? pos[before] : pos[w], pos[w], pos[p], after >= 0 ? pos[after] : pos[p],
                     before >= 0, after >= 0, u);
}

void PieceTracks::evaluate(double t, Interpolation interpolation, double* out) const {
  double tau = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 1.0;
  for (std::size_t v = 0; v < pos.size(); ++v) {
    double f = grows[v] ? 1.0 - tau : tau;  // fraction of the way from pos toward the root/target
    Vec3 p = pos[v];
    if (f > 0) {
      if (mode[v] == kTree) p = along_tree(int(v), f * up_[v], interpolation);
      else if (mode[v] == kStraight) p = f >= 1 ? target[v] : mix(pos[v], target[v], f);
    }
    out[3 * v] = p[0], out[3 * v + 1] = p[1], out[3 * v + 2] = p[2];
  }
}

}  // namespace coremorph

// Mesh file readers: OFF, OBJ, PLY (ascii and binary, ply_reader.cpp) and STL (ascii and binary).
//
// These are our own, not CGAL's IO::read_polygon_soup: fuzzing found CGAL's PLY reader calling
// back() on an empty vector for a "property" line before any "element" (undefined behaviour,
// a crash in Blender). Every count here is checked against the bytes that remain before any
// allocation, every index against the vertices read, and every failure is an InputError that
// names the file and the line.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/mesh_io.hpp"
#include "detail/mesh_text.hpp"
#include "detail/ply_reader.hpp"

namespace coremorph {
namespace {

using detail::Failure;
using detail::Lines;
using detail::add_polygon;
using detail::file_text;
using detail::lower_extension;
using detail::parse_double;
using detail::parse_index;
using detail::point;
using detail::read_ply;

TriangleMesh read_off(const std::string& text, const Failure& fail) {
  Lines lines(text);
  std::vector<std::string> t;
  if (!lines.next(t) || t[0].size() < 3 || t[0].compare(t[0].size() - 3, 3, "OFF") != 0)
    fail("not an OFF file (no OFF header)", lines.number());
  std::vector<std::string> counts(t.begin() + 1, t.end());
  if (counts.empty()) {
    if (!lines.next(t)) fail("no vertex and face counts", lines.number());
    counts = t;
  }
  long long nv = 0, nf = 0;
  if (counts.size() < 2 || !parse_index(counts[0], nv) || !parse_index(counts[1], nf) || nv < 0 || nf < 0)
    fail("bad vertex and face counts", lines.number());
  // Each vertex or face takes at least two bytes ("0\n"): larger counts cannot be in the file.
  if (std::size_t(nv) + std::size_t(nf) > lines.remaining_bytes() / 2 + 1)
    fail("the counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) + " faces) exceed the file's size");
  TriangleMesh m;
  m.vertices.reserve(std::size_t(nv));
  for (long long v = 0; v < nv; ++v) {
    if (!lines.next(t)) fail("the file ends after " + std::to_string(v) + " of " + std::to_string(nv) + " vertices");
    m.vertices.push_back(point(t, 0, fail, lines.number()));
  }
  std::vector<long long> poly;
  for (long long f = 0; f < nf; ++f) {
    if (!lines.next(t)) fail("the file ends after " + std::to_string(f) + " of " + std::to_string(nf) + " faces");
    long long n = 0;
    if (!parse_index(t[0], n) || n < 0 || std::size_t(n) + 1 > t.size()) fail("malformed face", lines.number());
    poly.clear();
    for (long long k = 0; k < n; ++k) {
      long long i = 0;
      if (!parse_index(t[std::size_t(k) + 1], i)) fail("malformed face index '" + t[std::size_t(k) + 1] + "'", lines.number());
      poly.push_back(i);
    }
    add_polygon(m, poly, fail, lines.number());
  }
  return m;
}

TriangleMesh read_obj(const std::string& text, const Failure& fail) {
  Lines lines(text);
  std::vector<std::string> t;
  TriangleMesh m;
  std::vector<long long> poly;
  while (lines.next(t)) {
    if (t[0] == "v") {
      m.vertices.push_back(point(t, 1, fail, lines.number()));
    } else if (t[0] == "f") {
      poly.clear();
      for (std::size_t k = 1; k < t.size(); ++k) {
        long long i = 0;
        if (!parse_index(t[k].substr(0, t[k].find('/')), i) || i == 0) fail("malformed face corner '" + t[k] + "'", lines.number());
        poly.push_back(i > 0 ? i - 1 : (long long)m.vertices.size() + i);  // negative: relative
      }
      add_polygon(m, poly, fail, lines.number());
    }
  }
  return m;
}

// One OBJ face corner "v", "v/t", "v/t/n" or "v//n": 0-based vertex and UV indices (uv -1:
// none); negative indices count back from the last element read.
void obj_corner(const std::string& corner, std::size_t vertices, std::size_t uvs, long long& v, long long& t,
                const Failure& fail, std::size_t line) {
  const std::size_t slash = corner.find('/');
  long long i = 0;
  if (!parse_index(corner.substr(0, slash), i) || i == 0) fail("malformed face corner '" + corner + "'", line);
  v = i > 0 ? i - 1 : (long long)vertices + i;
  t = -1;
  if (slash == std::string::npos) return;
  const std::size_t second = corner.find('/', slash + 1);
  const std::string uv = corner.substr(slash + 1, second == std::string::npos ? std::string::npos : second - slash - 1);
  if (uv.empty()) return;
  if (!parse_index(uv, i) || i == 0) fail("malformed face corner '" + corner + "'", line);
  t = i > 0 ? i - 1 : (long long)uvs + i;
}

// Welds the STL's per-facet corners by exact position.
TriangleMesh from_corners(const std::vector<Vec3>& corners) {
  TriangleMesh m;
  std::map<Vec3, int> index;
  for (std::size_t c = 0; c + 2 < corners.size(); c += 3) {
    Tri f{};
    for (int k = 0; k < 3; ++k) {
      auto it = index.emplace(corners[c + k], int(m.vertices.size())).first;
      if (it->second == int(m.vertices.size())) m.vertices.push_back(corners[c + k]);
      f[k] = it->second;
    }
    m.faces.push_back(f);
  }
  return m;
}

TriangleMesh read_stl(const std::string& text, const Failure& fail) {
  if (text.size() >= 84) {
    std::uint32_t n = 0;
    std::memcpy(&n, text.data() + 80, 4);
    if (text.size() == 84 + 50 * std::uint64_t(n)) {
      std::vector<Vec3> corners;
      corners.reserve(3 * std::size_t(n));
      for (std::uint32_t f = 0; f < n; ++f)
        for (int k = 0; k < 3; ++k) {
          float xyz[3];
          std::memcpy(xyz, text.data() + 84 + 50 * std::size_t(f) + 12 + 12 * k, 12);
          corners.push_back({xyz[0], xyz[1], xyz[2]});
        }
      return from_corners(corners);
    }
  }
  Lines lines(text);
  std::vector<std::string> t;
  if (!lines.next(t) || t[0] != "solid") fail("not an STL file (neither binary nor 'solid' ascii)");
  std::vector<Vec3> corners;
  int in_loop = -1;
  while (lines.next(t)) {
    if (t[0] == "outer") {
      in_loop = 0;
    } else if (t[0] == "vertex") {
      if (in_loop < 0 || in_loop >= 3) fail("a 'vertex' outside a three-vertex loop", lines.number());
      corners.push_back(point(t, 1, fail, lines.number()));
      ++in_loop;
    } else if (t[0] == "endloop") {
      if (in_loop != 3) fail("a facet loop without exactly three vertices", lines.number());
      in_loop = -1;
    }
  }
  if (in_loop >= 0) fail("the file ends inside a facet");
  return from_corners(corners);
}

}  // namespace

TexturedMesh read_textured_obj(const std::string& path) {
  Failure fail(path);
  const std::string text = file_text(path, fail);
  Lines lines(text);
  std::vector<std::string> t;
  TexturedMesh m;
  std::vector<Vec2> uvs;
  std::vector<long long> poly, poly_uv;
  std::vector<std::array<long long, 3>> tri_uv;
  bool every_corner_has_uv = true;
  while (lines.next(t)) {
    if (t[0] == "v") {
      m.vertices.push_back(point(t, 1, fail, lines.number()));
    } else if (t[0] == "vt") {
      Vec2 uv{};
      if (t.size() < 3 || !parse_double(t[1], uv.x) || !parse_double(t[2], uv.y))
        fail("a texture coordinate needs two numbers", lines.number());
      uvs.push_back(uv);
    } else if (t[0] == "f") {
      poly.clear(), poly_uv.clear();
      for (std::size_t k = 1; k < t.size(); ++k) {
        long long v = 0, uv = 0;
        obj_corner(t[k], m.vertices.size(), uvs.size(), v, uv, fail, lines.number());
        poly.push_back(v), poly_uv.push_back(uv);
        if (uv < 0) every_corner_has_uv = false;
        else if (uv >= (long long)uvs.size()) fail("a face refers to a missing texture coordinate", lines.number());
      }
      add_polygon(m.faces, m.vertices.size(), poly, fail, lines.number());
      for (std::size_t k = 1; k + 1 < poly_uv.size(); ++k) tri_uv.push_back({poly_uv[0], poly_uv[k], poly_uv[k + 1]});
    } else if (t[0] == "mtllib" && t.size() > 1) {
      std::string name = t[1];
      for (std::size_t k = 2; k < t.size(); ++k) name += " " + t[k];
      m.material_libraries.push_back(name);
    }
  }
  if (m.vertices.empty() || m.faces.empty()) fail("no vertices or faces");
  if (m.vertices.size() > std::size_t(std::numeric_limits<int>::max()))
    fail("more vertices than a mesh can index (" + std::to_string(m.vertices.size()) + ")");
  if (every_corner_has_uv && !uvs.empty()) {
    m.corner_uvs.reserve(tri_uv.size());
    for (const auto& c : tri_uv) m.corner_uvs.push_back({uvs[std::size_t(c[0])], uvs[std::size_t(c[1])], uvs[std::size_t(c[2])]});
  }
  return m;
}

TriangleMesh read_mesh(const std::string& path) {
  Failure fail(path);
  const std::string ext = lower_extension(path);
  if (ext != "off" && ext != "obj" && ext != "ply" && ext != "stl")
    fail("unknown mesh format '." + ext + "' (use .off, .obj, .ply or .stl)");
  const std::string text = file_text(path, fail);
  TriangleMesh m = ext == "off" ? read_off(text, fail) : ext == "obj" ? read_obj(text, fail)
                 : ext == "ply" ? read_ply(text, fail) : read_stl(text, fail);
  if (m.vertices.size() > std::size_t(std::numeric_limits<int>::max()))
    fail("more vertices than a mesh can index (" + std::to_string(m.vertices.size()) + ")");
  if (m.faces.empty()) fail("no faces");
  return m;
}

}  // namespace coremorph

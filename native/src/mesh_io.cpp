// Mesh file readers: OFF, OBJ, PLY (ascii and binary) and STL (ascii and binary).
//
// These are our own, not CGAL's IO::read_polygon_soup: fuzzing found CGAL's PLY reader calling
// back() on an empty vector for a "property" line before any "element" (undefined behaviour,
// a crash in Blender). Every count here is checked against the bytes that remain before any
// allocation, every index against the vertices read, and every failure is an InputError that
// names the file and the line.
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/mesh_io.hpp"

namespace coremorph {
namespace {

class Failure {
 public:
  explicit Failure(std::string path) : path_(std::move(path)) {}
  [[noreturn]] void operator()(const std::string& what, std::size_t line = 0) const {
    throw InputError(path_ + ": " + what + (line ? " (line " + std::to_string(line) + ")" : ""));
  }

 private:
  std::string path_;
};

// Text lines with comments ('#') and blank lines dropped; numbers parsed strictly.
class Lines {
 public:
  explicit Lines(const std::string& text) : text_(text) {}
  bool next(std::vector<std::string>& tokens) {
    while (pos_ < text_.size()) {
      std::size_t end = text_.find('\n', pos_);
      if (end == std::string::npos) end = text_.size();
      const auto line_end = text_.begin() + std::ptrdiff_t(end);
      const std::size_t stop = std::size_t(std::find(text_.begin() + std::ptrdiff_t(pos_), line_end, '#') - text_.begin());
      // Split in place: a string stream per line took most of the time on large scans.
      tokens.clear();
      for (std::size_t i = pos_; i < stop;) {
        while (i < stop && std::isspace((unsigned char)text_[i])) ++i;
        const std::size_t start = i;
        while (i < stop && !std::isspace((unsigned char)text_[i])) ++i;
        if (i > start) tokens.emplace_back(text_, start, i - start);
      }
      pos_ = end + 1;
      ++number_;
      if (!tokens.empty()) return true;
    }
    return false;
  }
  std::size_t number() const { return number_; }
  std::size_t remaining_bytes() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  const std::string& text_;
  std::size_t pos_ = 0, number_ = 0;
};

bool parse_double(const std::string& s, double& out) {
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0';
}

bool parse_index(const std::string& s, long long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(s.c_str(), &end, 10);
  return end != s.c_str() && *end == '\0' && errno == 0;
}

void add_polygon(std::vector<Tri>& faces, std::size_t vertex_count, const std::vector<long long>& poly, const Failure& fail,
                 std::size_t line) {
  if (poly.size() < 3) fail("a face has fewer than 3 vertices", line);
  for (long long i : poly)
    if (i < 0 || i >= (long long)vertex_count)
      fail("a face refers to vertex " + std::to_string(i) + ", but there are " + std::to_string(vertex_count) + " vertices",
           line);
  for (std::size_t k = 1; k + 1 < poly.size(); ++k) faces.push_back({int(poly[0]), int(poly[k]), int(poly[k + 1])});
}

void add_polygon(TriangleMesh& m, const std::vector<long long>& poly, const Failure& fail, std::size_t line) {
  add_polygon(m.faces, m.vertices.size(), poly, fail, line);
}

Vec3 point(const std::vector<std::string>& t, std::size_t first, const Failure& fail, std::size_t line) {
  Vec3 p{};
  if (t.size() < first + 3) fail("a vertex needs three coordinates", line);
  for (int k = 0; k < 3; ++k)
    if (!parse_double(t[first + k], p[k])) fail("'" + t[first + k] + "' is not a number", line);
  return p;
}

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

// PLY: the header names elements and their properties; only vertex x, y, z and the face
// index list are kept, every other element and property is skipped.
struct PlyProperty {
  std::string name;
  int type = 0;        // byte size: 1, 2, 4, 8; negative for float types (-4, -8)
  bool is_signed = true;
  bool list = false;
  int count_type = 0;  // list count: byte size
  bool count_signed = true;
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

bool ply_type(const std::string& s, int& size, bool& is_signed) {
  static const std::map<std::string, std::pair<int, bool>> types = {
      {"char", {1, true}},    {"int8", {1, true}},     {"uchar", {1, false}},  {"uint8", {1, false}},
      {"short", {2, true}},   {"int16", {2, true}},    {"ushort", {2, false}}, {"uint16", {2, false}},
      {"int", {4, true}},     {"int32", {4, true}},    {"uint", {4, false}},   {"uint32", {4, false}},
      {"float", {-4, true}},  {"float32", {-4, true}}, {"double", {-8, true}}, {"float64", {-8, true}}};
  auto it = types.find(s);
  if (it == types.end()) return false;
  size = it->second.first;
  is_signed = it->second.second;
  return true;
}

class PlyBody {
 public:
  PlyBody(const std::string& text, std::size_t pos, int format, const Failure& fail)
      : text_(text), pos_(pos), format_(format), fail_(fail) {}

  double scalar(int type, bool is_signed) {
    if (format_ == 0) {
      std::string tok = token();
      double v = 0;
      if (!parse_double(tok, v)) fail_("'" + tok + "' is not a number in the PLY data");
      return v;
    }
    int size = std::abs(type);
    if (pos_ + size > text_.size()) fail_("the PLY data ends early");
    unsigned char b[8];
    std::memcpy(b, text_.data() + pos_, size);
    pos_ += size;
    if (format_ == 2) std::reverse(b, b + size);  // big endian
    if (type == -4) { float f; std::memcpy(&f, b, 4); return f; }
    if (type == -8) { double d; std::memcpy(&d, b, 8); return d; }
    std::uint64_t u = 0;
    std::memcpy(&u, b, size);
    if (is_signed && size < 8 && (u >> (8 * size - 1)) & 1) u |= ~std::uint64_t(0) << (8 * size);  // sign-extend
    return is_signed ? double(std::int64_t(u)) : double(u);
  }
  std::size_t remaining() const { return pos_ < text_.size() ? text_.size() - pos_ : 0; }

 private:
  std::string token() {
    while (pos_ < text_.size() && std::isspace((unsigned char)text_[pos_])) ++pos_;
    std::size_t start = pos_;
    while (pos_ < text_.size() && !std::isspace((unsigned char)text_[pos_])) ++pos_;
    if (start == pos_) fail_("the PLY data ends early");
    return text_.substr(start, pos_ - start);
  }
  const std::string& text_;
  std::size_t pos_;
  int format_;  // 0 ascii, 1 little endian, 2 big endian
  const Failure& fail_;
};

TriangleMesh read_ply(const std::string& text, const Failure& fail) {
  std::size_t pos = 0, line_no = 0;
  auto header_line = [&](std::vector<std::string>& t) {
    if (pos >= text.size()) fail("the PLY header has no end_header");
    std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) end = text.size();
    std::istringstream in(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_no;
    t.clear();
    for (std::string s; in >> s;) t.push_back(s);
  };
  std::vector<std::string> t;
  header_line(t);
  if (t.empty() || t[0] != "ply") fail("not a PLY file (no 'ply' magic)", 1);
  int format = -1;
  std::vector<PlyElement> elements;
  for (;;) {
    header_line(t);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() < 2) fail("malformed format line", line_no);
      format = t[1] == "ascii" ? 0 : t[1] == "binary_little_endian" ? 1 : t[1] == "binary_big_endian" ? 2 : -1;
      if (format < 0) fail("unknown PLY format '" + t[1] + "'", line_no);
    } else if (t[0] == "element") {
      long long n = 0;
      if (t.size() < 3 || !parse_index(t[2], n) || n < 0) fail("malformed element line", line_no);
      elements.push_back({t[1], std::uint64_t(n), {}});
    } else if (t[0] == "property") {
      if (elements.empty()) fail("a property before any element", line_no);
      PlyProperty p;
      bool ok = t.size() >= 3;
      if (ok && t[1] == "list") {
        p.list = true;
        ok = t.size() >= 5 && ply_type(t[2], p.count_type, p.count_signed) && p.count_type > 0 &&
             ply_type(t[3], p.type, p.is_signed);
        if (ok) p.name = t[4];
      } else if (ok) {
        ok = ply_type(t[1], p.type, p.is_signed);
        p.name = t[2];
      }
      if (!ok) fail("malformed property line", line_no);
      elements.back().properties.push_back(p);
    } else {
      fail("unknown PLY header line '" + t[0] + "'", line_no);
    }
  }
  if (format < 0) fail("the PLY header has no format line");
  PlyBody body(text, pos, format, fail);
  TriangleMesh m;
  std::vector<long long> poly;
  for (const PlyElement& e : elements) {
    // Every item takes at least one byte per property: larger counts cannot be in the file.
    if (e.count > body.remaining() / std::max<std::size_t>(1, e.properties.size()))
      fail("element '" + e.name + "' claims " + std::to_string(e.count) + " items, more than the file holds");
    const bool vertex = e.name == "vertex", face = e.name == "face";
    for (std::uint64_t item = 0; item < e.count; ++item) {
      Vec3 p{};
      int found = 0;
      for (const PlyProperty& prop : e.properties) {
        if (!prop.list) {
          double v = body.scalar(prop.type, prop.is_signed);
          if (vertex && prop.name.size() == 1 && prop.name[0] >= 'x' && prop.name[0] <= 'z') {
            p[prop.name[0] - 'x'] = v;
            found |= 1 << (prop.name[0] - 'x');
          }
          continue;
        }
        double n = body.scalar(prop.count_type, prop.count_signed);
        if (!(n >= 0) || n > double(body.remaining())) fail("a PLY list has a bad length");
        const bool indices = face && (prop.name == "vertex_indices" || prop.name == "vertex_index");
        poly.clear();
        for (std::size_t k = 0; k < std::size_t(n); ++k) {
          double i = body.scalar(prop.type, prop.is_signed);
          if (indices) {
            if (i != std::floor(i) || std::abs(i) > 1e15) fail("a face index is not an integer");
            poly.push_back((long long)i);
          }
        }
        if (indices) add_polygon(m, poly, fail, 0);
      }
      if (vertex) {
        if (found != 7) fail("the vertex element lacks an x, y or z property");
        m.vertices.push_back(p);
      }
    }
  }
  return m;
}

std::string lower_extension(const std::string& path) {
  std::size_t dot = path.find_last_of('.');
  std::string ext = dot == std::string::npos ? "" : path.substr(dot + 1);
  for (char& c : ext) c = char(std::tolower((unsigned char)c));
  return ext;
}

std::string file_text(const std::string& path, const Failure& fail) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot open the file");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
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

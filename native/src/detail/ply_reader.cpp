// The PLY reader: the header parsed line by line, then each element's items read from the
// body, every count checked against the bytes that remain before anything is allocated.
#include "detail/ply_reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>
#include <utility>
#include <vector>

namespace coremorph::detail {
namespace {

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

struct PlyHeader {
  int format = -1;  // 0 ascii, 1 little endian, 2 big endian
  std::vector<PlyElement> elements;
  std::size_t body = 0;  // where the data start
};

// One "property" line: a scalar "property TYPE NAME" or a list "property list COUNT TYPE NAME".
PlyProperty ply_property(const std::vector<std::string>& t, std::size_t line_no, const Failure& fail) {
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
  return p;
}

PlyHeader read_ply_header(const std::string& text, const Failure& fail) {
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
  PlyHeader h;
  for (;;) {
    header_line(t);
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header") break;
    if (t[0] == "format") {
      if (t.size() < 2) fail("malformed format line", line_no);
      h.format = t[1] == "ascii" ? 0 : t[1] == "binary_little_endian" ? 1 : t[1] == "binary_big_endian" ? 2 : -1;
      if (h.format < 0) fail("unknown PLY format '" + t[1] + "'", line_no);
    } else if (t[0] == "element") {
      long long n = 0;
      if (t.size() < 3 || !parse_index(t[2], n) || n < 0) fail("malformed element line", line_no);
      h.elements.push_back({t[1], std::uint64_t(n), {}});
    } else if (t[0] == "property") {
      if (h.elements.empty()) fail("a property before any element", line_no);
      h.elements.back().properties.push_back(ply_property(t, line_no, fail));
    } else {
      fail("unknown PLY header line '" + t[0] + "'", line_no);
    }
  }
  if (h.format < 0) fail("the PLY header has no format line");
  h.body = pos;
  return h;
}

// One element's items: the vertices' x, y, z and the faces' index lists go into m, the rest is
// read past.
void read_ply_element(const PlyElement& e, PlyBody& body, TriangleMesh& m, std::vector<long long>& poly, const Failure& fail) {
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

}  // namespace

TriangleMesh read_ply(const std::string& text, const Failure& fail) {
  const PlyHeader header = read_ply_header(text, fail);
  PlyBody body(text, header.body, header.format, fail);
  TriangleMesh m;
  std::vector<long long> poly;
  for (const PlyElement& e : header.elements) {
    // Every item takes at least one byte per property: larger counts cannot be in the file.
    if (e.count > body.remaining() / std::max<std::size_t>(1, e.properties.size()))
      fail("element '" + e.name + "' claims " + std::to_string(e.count) + " items, more than the file holds");
    read_ply_element(e, body, m, poly, fail);
  }
  return m;
}

}  // namespace coremorph::detail

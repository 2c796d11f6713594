// The mesh readers' shared pieces (mesh_text.hpp).
#include "detail/mesh_text.hpp"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace coremorph::detail {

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

}  // namespace coremorph::detail

// Which of TetGen's tetrahedra fill a solid, and where its faces are (design in tet_inside.hpp).
#include "detail/tet_inside.hpp"

#include <unordered_map>

#include "detail/tet_faces.hpp"

namespace coremorph::detail {
namespace {

// The solid's faces by their corners.
using FaceIndex = std::unordered_map<FaceKey, int, FaceKeyHash>;
FaceIndex face_index(const std::vector<Tri>& faces) {
  FaceIndex index(2 * faces.size());
  for (std::size_t f = 0; f < faces.size(); ++f) index.emplace(sorted_key(faces[f]), int(f));
  return index;
}

// The solid's face that is face i of tetrahedron t, or −1. Only a face whose corners are all
// surface points (numbered first, below `surface`) can be one, which spares most lookups.
int solid_face(const FaceIndex& index, const std::array<int, 4>& t, int i, int surface) {
  for (int k = 0; k < 4; ++k)
    if (k != i && t[std::size_t(k)] >= surface) return -1;
  const auto it = index.find(sorted_key(outward_face(t, i)));
  return it == index.end() ? -1 : it->second;
}

}  // namespace

std::vector<std::array<int, 4>> inside_tets(const TetMesh& tm, const std::vector<Tri>& faces, int surface) {
  const FaceIndex index = face_index(faces);
  const std::size_t n = tm.tets.size();
  std::vector<std::array<char, 4>> wall(n);
  std::vector<char> in(n, 0);
  std::vector<int> todo;
  for (std::size_t t = 0; t < n; ++t)
    for (int i = 0; i < 4; ++i) {
      const int f = solid_face(index, tm.tets[t], i, surface);
      wall[t][std::size_t(i)] = f >= 0;
      if (f >= 0 && !in[t] && same_orientation(faces[std::size_t(f)], outward_face(tm.tets[t], i))) in[t] = 1, todo.push_back(int(t));
    }
  while (!todo.empty()) {
    const std::size_t t = std::size_t(todo.back());
    todo.pop_back();
    for (std::size_t i = 0; i < 4; ++i) {
      const int next = tm.neighbours[t][i];
      if (next >= 0 && !wall[t][i] && !in[std::size_t(next)]) in[std::size_t(next)] = 1, todo.push_back(next);
    }
  }
  std::vector<std::array<int, 4>> out;
  for (std::size_t t = 0; t < n; ++t)
    if (in[t]) out.push_back(tm.tets[t]);
  return out;
}

std::vector<std::pair<int, int>> locate_faces(const std::vector<std::array<int, 4>>& tets, const std::vector<Tri>& faces, int surface) {
  const FaceIndex index = face_index(faces);
  std::vector<std::pair<int, int>> at(faces.size(), {-1, -1});
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int i = 0; i < 4; ++i)
      if (const int f = solid_face(index, tets[t], i, surface); f >= 0 && at[std::size_t(f)].first < 0) at[std::size_t(f)] = {int(t), i};
  return at;
}

}  // namespace coremorph::detail

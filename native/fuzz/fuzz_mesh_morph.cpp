// Fuzz target: the 3D growth morph on two meshes built from the bytes. Half the inputs are
// primitives (tetrahedron, box, octahedron) placed on a coarse grid, so that shared and
// coplanar faces and touching shapes are common, with some vertices perturbed; the other
// half are small random soups (open, non-manifold, degenerate, self-intersecting).
// Bad input must come back as InputError; anything else is a finding.
#include <cstdlib>
#include <vector>

#include "coremorph/errors.hpp"
#include "coremorph/mesh_morph.hpp"
#include "fuzz_input.hpp"

using namespace coremorph;

namespace {

TriangleMesh primitive(int kind) {
  TriangleMesh m;
  switch (kind % 3) {
    case 0:
      m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
      m.faces = {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}};
      break;
    case 1:
      m.vertices = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
      m.faces = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                 {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
      break;
    default:
      m.vertices = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
      m.faces = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  }
  return m;
}

TriangleMesh placed_primitive(fuzz::FuzzInput& in, double unit) {
  TriangleMesh m = primitive(in.byte());
  double size = 0.25 * (1 + in.below(8));
  double offset[3] = {0.25 * (in.below(9) - 4), 0.25 * (in.below(9) - 4), 0.25 * (in.below(9) - 4)};
  for (Vec3& v : m.vertices)
    for (int k = 0; k < 3; ++k) v[k] = unit * (v[k] * size + offset[k]);
  int perturbations = in.below(3);
  for (int p = 0; p < perturbations; ++p) {
    Vec3& v = m.vertices[in.below(int(m.vertices.size()))];
    v[in.below(3)] += 0.01 * in.coordinate(unit);
  }
  return m;
}

TriangleMesh random_soup(fuzz::FuzzInput& in, double unit) {
  TriangleMesh m;
  int nv = 1 + in.below(10), nf = in.below(14);
  for (int v = 0; v < nv; ++v) m.vertices.push_back({in.coordinate(unit), in.coordinate(unit), in.coordinate(unit)});
  for (int f = 0; f < nf; ++f) {
    // Indices may be out of range or repeated: the validation must say so.
    int a = in.below(nv + 1) - (in.byte() == 255 ? 100 : 0), b = in.below(nv + 1), c = in.below(nv + 1);
    m.faces.push_back({a, b, c});
  }
  return m;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::FuzzInput in(data, size);
  std::uint8_t flags = in.byte();
  double unit = in.scale();
  MeshMorphOptions options;
  options.method = (flags & 1) ? GrowthMethod::Projection : GrowthMethod::Perimeter;
  if (flags & 0x40) options.edge_length = 0.3 * unit;
  TriangleMesh a = (flags & 2) ? random_soup(in, unit) : placed_primitive(in, unit);
  TriangleMesh b = (flags & 4) ? random_soup(in, unit) : placed_primitive(in, unit);
  try {
    MeshMorph m = morph_meshes(a, b, options);
    for (const MeshPiece& piece : m.pieces) {
      std::vector<double> frame(3 * piece.vertex_count());
      for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) {
        piece.evaluate(t, Interpolation::Linear, frame.data());
        for (double v : frame)
          if (!std::isfinite(v)) std::abort();
      }
      for (const Tri& f : piece.faces())
        for (int i : f)
          if (i < 0 || std::size_t(i) >= piece.vertex_count()) std::abort();
    }
  } catch (const InputError&) {
  }
  return 0;
}

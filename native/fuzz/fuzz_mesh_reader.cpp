// Fuzz target: the mesh file readers (OFF, OBJ, PLY, STL through CGAL's polygon-soup readers).
// The first byte picks the format; the rest is the file. A corrupt file must come back as
// InputError; a crash, a hang or another exception is a finding.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "coremorph/errors.hpp"
#include "coremorph/mesh_io.hpp"

using namespace coremorph;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* formats[] = {"off", "obj", "ply", "stl"};
  static const std::string dir = [] {
    const char* shm = "/dev/shm";
    return std::string(access(shm, W_OK) == 0 ? shm : "/tmp");
  }();
  const std::string path = dir + "/coremorph_fuzz_" + std::to_string(getpid()) + "." + formats[data[0] % 4];
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(data + 1, 1, size - 1, f);
    std::fclose(f);
  } else {
    std::abort();
  }
  try {
    TriangleMesh m = read_mesh(path);
    for (const Tri& t : m.faces)
      for (int i : t)
        if (i < 0 || std::size_t(i) >= m.vertices.size()) {
          // Out-of-range indices must be refused by the reader, not passed on.
          std::remove(path.c_str());
          std::abort();
        }
  } catch (const InputError&) {
  }
  std::remove(path.c_str());
  return 0;
}

// TetGen behind tet_mesher.hpp. Why TetGen and not CGAL's Mesh_3: Mesh_3 remeshes the boundary
// (the frames then show a cell-sized copy of the models, not their own triangles), and CGAL 5.5
// has no constrained Delaunay tetrahedralisation; TetGen's -Y keeps every input triangle.
//
// TetGen runs in a child process: Debian's build keeps its assertions (abort) and frees its
// memory twice after an error (a crash), and neither may take the host (Blender) down. The child
// shares the parent's memory copy-on-write, so only the result crosses, through a pipe. It only
// meshes and writes: no Python, no locks of other threads but malloc's (which fork resets).
#define TETLIBRARY
#include <tetgen.h>

#include "detail/tet_mesher.hpp"

#include <fcntl.h>
#include <malloc.h>
#include <poll.h>
#include <signal.h>
#include <stdio_ext.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

namespace coremorph::detail {
namespace {

std::string reason(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "an internal error";
    case 3: return "a self-intersection of the surface";
    case 4: return "a feature smaller than its tolerance";
    case 5: return "two very close faces";
    case 10: return "an input error";
    default: return "error " + std::to_string(code);
  }
}

double signed_volume(const std::vector<Vec3>& p, const std::array<int, 4>& t) {
  const Vec3 &a = p[std::size_t(t[0])], &b = p[std::size_t(t[1])], &c = p[std::size_t(t[2])], &d = p[std::size_t(t[3])];
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]},
               w[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]);
}

bool write_all(int fd, const void* data, std::size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    const ssize_t n = ::write(fd, p, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n, size -= std::size_t(n);
  }
  return true;
}

// Ends a result that arrived whole, so that the parent need not wait for the child's exit code.
constexpr std::int64_t kDone = 0x656e6f4474655474;

void wait_for(pid_t pid, int* status) {
  int ignored = 0;
  while (::waitpid(pid, status ? status : &ignored, 0) < 0 && errno == EINTR) {
  }
}

// Exit codes of the child: 0 done, 100 + TetGen's error, 98 a write failed, 99 anything else.
[[noreturn]] void child(int fd, const std::vector<Vec3>& points, const std::vector<Tri>& faces, const std::vector<Vec3>& interior,
                        std::string switches) {
  for (int s : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) ::signal(s, SIG_DFL);  // the host's crash handlers
  // Other threads' pipes stay open in a child, which would hold their readers until it ends.
  if (::dup2(fd, 3) == 3) fd = 3, ::close_range(4, ~0u, 0);
  if (int null = ::open("/dev/null", O_WRONLY); null >= 0) ::dup2(null, 1), ::dup2(null, 2);
  // TetGen's large blocks come from fresh pages, not from the parent's freed heap, whose every
  // page written would be copied first (a fixed threshold ends glibc's sliding one).
  ::mallopt(M_MMAP_THRESHOLD, 64 * 1024);
  // Another thread of the parent may have held stdio's locks when it forked: print unlocked.
  __fsetlocking(stdout, FSETLOCKING_BYCALLER);
  __fsetlocking(stderr, FSETLOCKING_BYCALLER);
  int code = 99;
  try {
    tetgenio in, out;
    in.firstnumber = 0;
    // Interior points join the input as loose points (TetGen -i inserts them one by one, far
    // slower); those outside the solid go with the tetrahedra carved away.
    const std::size_t n = points.size() + interior.size();
    in.numberofpoints = int(n);
    in.pointlist = new REAL[3 * n];
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t k = 0; k < 3; ++k) in.pointlist[3 * i + k] = i < points.size() ? points[i][k] : interior[i - points.size()][k];
    in.numberoffacets = int(faces.size());
    in.facetlist = new tetgenio::facet[faces.size()];
    for (std::size_t i = 0; i < faces.size(); ++i) {
      tetgenio::facet& f = in.facetlist[i];
      tetgenio::init(&f);
      f.numberofpolygons = 1;
      f.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&f.polygonlist[0]);
      f.polygonlist[0].numberofvertices = 3;
      f.polygonlist[0].vertexlist = new int[3];
      for (std::size_t k = 0; k < 3; ++k) f.polygonlist[0].vertexlist[k] = faces[i][k];
    }
    tetrahedralize(switches.data(), &in, &out);
    const std::int64_t counts[3] = {out.numberofpoints, out.numberoftetrahedra, out.numberofcorners};
    const std::size_t tets = std::size_t(out.numberoftetrahedra);
    code = write_all(fd, counts, sizeof counts) &&
                   write_all(fd, out.pointlist, sizeof(REAL) * 3 * std::size_t(out.numberofpoints)) &&
                   write_all(fd, out.tetrahedronlist, sizeof(int) * std::size_t(out.numberofcorners) * tets) &&
                   (out.neighborlist != nullptr || tets == 0) && write_all(fd, out.neighborlist, sizeof(int) * 4 * tets) &&
                   write_all(fd, &kDone, sizeof kDone)
               ? 0
               : 98;
    ::close(fd);  // the parent goes on while this process frees its memory and ends
  } catch (int error) {
    code = 100 + std::min(error, 100);
  } catch (...) {
  }
  ::_exit(code);
}

// How long TetGen may run: far beyond what a surface of this size takes (about 50 µs a face),
// so that only its rare endless loops on near-degenerate faces reach it.
std::chrono::milliseconds time_limit(std::size_t size) { return std::chrono::milliseconds(60000 + 2 * std::int64_t(size)); }

// Whether the data ends as a whole result does.
bool whole(const std::vector<char>& data) {
  std::int64_t tail = 0;
  if (data.size() < 3 * sizeof tail) return false;
  std::memcpy(&tail, data.data() + data.size() - sizeof tail, sizeof tail);
  return tail == kDone;
}

// Runs TetGen in a child; returns the raw result (its end mark dropped), or throws
// TetMeshFailed. A child that sent a whole result is left to `ending` when given.
std::vector<char> run_isolated(const std::vector<Vec3>& points, const std::vector<Tri>& faces, const std::vector<Vec3>& interior,
                               const std::string& switches, TetGenChild* ending) {
  int fd[2];
  if (::pipe2(fd, O_CLOEXEC) != 0) throw TetMeshFailed(std::string("cannot start TetGen: ") + std::strerror(errno));
  ::fcntl(fd[0], F_SETPIPE_SZ, 1 << 20);  // fewer round trips for a large result (a hint: may fail)
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fd[0]), ::close(fd[1]);
    throw TetMeshFailed(std::string("cannot start TetGen: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fd[0]);
    child(fd[1], points, faces, interior, switches);
  }
  ::close(fd[1]);
  std::vector<char> data;
  std::size_t size = 0;
  const auto deadline = std::chrono::steady_clock::now() + time_limit(faces.size() + interior.size());
  bool late = false;
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    pollfd ready{fd[0], POLLIN, 0};
    const int polled = left.count() > 0 ? ::poll(&ready, 1, int(left.count())) : 0;
    if (polled < 0 && errno == EINTR) continue;
    if (polled == 0) {
      late = true;
      ::kill(pid, SIGKILL);
      break;
    }
    if (data.size() - size < (1 << 20)) data.resize(std::max<std::size_t>(2 * data.size(), 1 << 21));
    const ssize_t n = ::read(fd[0], data.data() + size, data.size() - size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    size += std::size_t(n);
  }
  ::close(fd[0]);
  data.resize(size);
  if (!late && whole(data)) {
    data.resize(data.size() - sizeof kDone);
    if (ending) ending->reset(pid);
    else wait_for(pid, nullptr);
    return data;
  }
  int status = 0;
  wait_for(pid, &status);
  if (late) throw TetMeshFailed("TetGen did not finish in time");
  if (WIFSIGNALED(status))
    throw TetMeshFailed(std::string("TetGen failed on the surface (") + ::strsignal(WTERMSIG(status)) + ")");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 99;
  if (code == 101) throw std::bad_alloc();  // TetGen's out of memory: the host's MemoryError, not bad input
  if (code >= 100) throw TetMeshFailed("TetGen could not tetrahedralise the surface: " + reason(code - 100));
  if (code == 0) throw TetMeshFailed("TetGen's result was cut short");
  throw TetMeshFailed("TetGen failed on the surface (exit " + std::to_string(code) + ")");
}

// The neighbours TetGen lists, each put at the corner it lies across from (found from the
// corners, so that neither TetGen's order nor the orientation fix above matters).
std::vector<std::array<int, 4>> neighbours_by_corner(const std::vector<std::array<int, 4>>& tets,
                                                     const std::vector<std::array<int, 4>>& listed) {
  std::vector<std::array<int, 4>> out(tets.size(), {-1, -1, -1, -1});
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int n : listed[t]) {
      if (n < 0) continue;
      if (std::size_t(n) >= tets.size()) throw TetMeshFailed("TetGen gave a malformed result");
      const auto& other = tets[std::size_t(n)];
      int across = -1, shared = 0;
      for (int i = 0; i < 4; ++i) {
        if (std::find(other.begin(), other.end(), tets[t][std::size_t(i)]) != other.end()) ++shared;
        else across = i;
      }
      if (shared != 3 || out[t][std::size_t(across)] >= 0) throw TetMeshFailed("TetGen gave malformed neighbours");
      out[t][std::size_t(across)] = n;
    }
  return out;
}

TetMesh parse(const std::vector<char>& data, const std::vector<Vec3>& points) {
  std::int64_t counts[3];
  if (data.size() < sizeof counts) throw TetMeshFailed("TetGen gave no result");
  std::memcpy(counts, data.data(), sizeof counts);
  const std::size_t np = std::size_t(counts[0]), nt = std::size_t(counts[1]);
  if (counts[2] != 4 || np < points.size() || data.size() != sizeof counts + 24 * np + 32 * nt)
    throw TetMeshFailed("TetGen gave a malformed result (" + std::to_string(np) + " points for " +
                        std::to_string(points.size()) + " on the surface)");
  TetMesh m;
  m.points.resize(np);
  m.tets.resize(nt);
  std::memcpy(m.points.data(), data.data() + sizeof counts, 24 * np);
  std::memcpy(m.tets.data(), data.data() + sizeof counts + 24 * np, 16 * nt);
  for (std::size_t i = 0; i < points.size(); ++i)
    if (m.points[i] != points[i]) throw TetMeshFailed("TetGen moved or reordered points of the surface");
  for (auto& t : m.tets) {
    for (int v : t)
      if (v < 0 || std::size_t(v) >= np) throw TetMeshFailed("TetGen gave a malformed result");
    if (signed_volume(m.points, t) < 0) std::swap(t[2], t[3]);
  }
  std::vector<std::array<int, 4>> listed(nt);
  std::memcpy(listed.data(), data.data() + sizeof counts + 24 * np + 16 * nt, 16 * nt);
  m.neighbours = neighbours_by_corner(m.tets, listed);
  return m;
}

}  // namespace

void TetGenChild::reset(int pid) {
  if (pid_ > 0) wait_for(pid_, nullptr);
  pid_ = pid;
}

TetMesh tetrahedralise_surface(const std::vector<Vec3>& points, const std::vector<Tri>& faces, const TetMeshOptions& options,
                               TetGenChild* ending) {
  // p: a piecewise linear complex; Y: no Steiner point on its faces; M: merge no coplanar faces
  // or close points (both would change the surface's triangles); z: zero-based; Q: quiet;
  // n: neighbours; F: no boundary faces or edges out (they are the input's).
  std::string switches = "pYMzQnF";
  char number[64];
  if (options.radius_edge > 0) std::snprintf(number, sizeof number, "q%.17g", options.radius_edge), switches += number;
  try {
    return parse(run_isolated(points, faces, options.interior, switches, ending), points);
  } catch (const TetMeshFailed&) {
    if (!(options.radius_edge > 0) && options.interior.empty()) throw;
  }
  // Refinement and point insertion are where TetGen fails: without the first, then without
  // the second, then with neither (the surface's points, and what boundary recovery needs).
  TetMeshOptions simpler = options;
  if (options.radius_edge > 0) simpler.radius_edge = 0;
  else simpler.interior.clear();
  return tetrahedralise_surface(points, faces, simpler, ending);
}

}  // namespace coremorph::detail

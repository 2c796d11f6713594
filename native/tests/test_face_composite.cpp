#include "coremorph/face_composite.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "coremorph/errors.hpp"
#include "detail/scan_holes.hpp"
#include "grid_face.hpp"

using namespace coremorph;

namespace {

// A bumpy height-field face (native/testing/grid_face.hpp) with a grey image and six landmarks.
FaceScan grid_face(int n, double bump, double shift) {
  FaceScan f = test_inputs::grid_face_mesh(n, bump, shift);
  f.image = {32, 32, 3, std::vector<std::uint8_t>(32 * 32 * 3, 128)};
  for (Vec2 p : {Vec2{-0.5, 0.4}, Vec2{0.5, 0.4}, Vec2{0.0, 0.3}, Vec2{0.0, -0.2}, Vec2{-0.3, -0.5}, Vec2{0.3, -0.5}})
    f.landmarks.push_back({p.x, p.y, test_inputs::grid_height(p.x, p.y, bump, shift)});
  return f;
}

const std::vector<std::pair<int, int>> kSegments = {{0, 1}, {2, 3}, {4, 5}};

}  // namespace

TEST(FaceComposite, IdenticalFacesAverageToThemselves) {
  FaceScan f = grid_face(20, 0.3, 0.0);
  CompositeResult r = composite({f, f, f}, kSegments, nullptr, {});
  ASSERT_EQ(r.vertices.size(), f.vertices.size());
  for (std::size_t v = 0; v < f.vertices.size(); ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(r.vertices[v][c], f.vertices[v][c], 1e-9);
  EXPECT_EQ(r.texture.pixels, f.image.pixels);
}

TEST(FaceComposite, SimilarityUndoesRotationScaleAndShift) {
  std::vector<Vec3> a = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<Vec3> b;
  for (const Vec3& p : a) b.push_back({2 * -p[1] + 3, 2 * p[0] - 1, 2 * p[2] + 0.5});  // 90° about z, ×2
  auto m = similarity(a, b);
  for (std::size_t k = 0; k < a.size(); ++k)
    for (int r = 0; r < 3; ++r)
      EXPECT_NEAR(m[r * 4] * a[k][0] + m[r * 4 + 1] * a[k][1] + m[r * 4 + 2] * a[k][2] + m[r * 4 + 3], b[k][r], 1e-12);
}

TEST(FaceComposite, WarpPointMapsSegmentEndsOntoTheOtherSegments) {
  std::vector<Segment> from = {{{0, 0}, {1, 0}}, {{0, 2}, {1, 2}}}, to = {{{0.1, 0}, {1.2, 0.1}}, {{0, 2.2}, {1, 2.1}}};
  Vec2 p = warp_point({0, 0}, from, to, {1e-4, 2, 0.5});
  EXPECT_NEAR(p.x, 0.1, 1e-3);
  EXPECT_NEAR(p.y, 0.0, 1e-3);
}

TEST(FaceComposite, BadInputIsNamed) {
  FaceScan f = grid_face(10, 0.3, 0.0);
  EXPECT_THROW(composite({f}, kSegments, nullptr, {}), InputError);
  FaceScan g = f;
  g.landmarks[1] = g.landmarks[0];  // a zero-length segment
  try {
    composite({f, g}, kSegments, nullptr, {});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("zero length"), std::string::npos) << e.what();
  }
}

// Fuzzing finding (native/fuzz/regressions/face_warp): non-finite input gave a NaN point, and
// far points could underflow every weight to zero.
TEST(FaceComposite, WarpRefusesNonFiniteInputAndStaysFiniteFarAway) {
  std::vector<Segment> from = {{{0, 0}, {1, 0}}, {{0, 2}, {1, 2}}}, to = {{{0.1, 0}, {1.2, 0.1}}, {{0, 2.2}, {1, 2.1}}};
  EXPECT_THROW(warp_point({NAN, 0}, from, to, {}), InputError);
  std::vector<Segment> bad = {{{0, 0}, {INFINITY, 0}}, {{0, 2}, {1, 2}}};
  EXPECT_THROW(warp_point({0, 0}, bad, to, {}), InputError);
  EXPECT_THROW(warp_point({0, 0}, from, to, {0.0, 2, 0.5}), InputError);  // a = 0
  std::vector<Segment> tiny = {{{0, 0}, {1e-300, 0}}, {{0, 2}, {1, 2}}};  // its squared length underflows
  EXPECT_THROW(warp_point({0, 0}, tiny, to, {}), InputError);
  Vec2 far = warp_point({1e90, -1e90}, from, to, {1e-4, 8, 0.5});
  EXPECT_TRUE(std::isfinite(far.x) && std::isfinite(far.y));
}

// Fuzzing finding (native/fuzz/regressions/face_warp): a NaN landmark reached an int
// conversion in the remeshing grid; out-of-range segment indices were not checked.
TEST(FaceComposite, NonFiniteLandmarksAndMissingSegmentEndsAreNamed) {
  FaceScan f = grid_face(10, 0.3, 0.0), g = f;
  g.landmarks[2] = {NAN, 0, 0};
  try {
    composite({f, g}, kSegments, nullptr, {});
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("face 1: landmark 2 is not a finite point"), std::string::npos) << e.what();
  }
  EXPECT_THROW(composite({f, f}, {{0, 1}, {2, 9}}, nullptr, {}), InputError);
}

TEST(FaceComposite, FacesStreamedThroughTheSpaceSumToTheComposite) {
  std::vector<FaceScan> faces = {grid_face(16, 0.3, 0.0), grid_face(20, 0.2, 0.05), grid_face(18, 0.4, -0.04)};
  faces[1].image.pixels.assign(faces[1].image.pixels.size(), 200);
  CompositeOptions opt;
  opt.weights = {1.0, 2.0, 1.0};
  CompositeResult whole = composite(faces, kSegments, nullptr, opt);
  const CompositeSpace space(faces[0], kSegments, nullptr, opt);
  std::vector<Vec3> sum(space.supermesh_vertices().size(), Vec3{0, 0, 0});
  std::vector<double> texels(std::size_t(space.texture_width()) * space.texture_height() * space.texture_channels(), 0.0);
  // Backwards, one face at a time: the order of the sums does not matter.
  for (int i = 2; i >= 0; --i) {
    space.check(faces[i]);
    CompositeSpace::Remeshed r = space.remesh(faces[i], i == 0);
    EXPECT_GT(r.placed, 0.5);
    for (std::size_t v = 0; v < sum.size(); ++v)
      for (int c = 0; c < 3; ++c) sum[v][c] += opt.weights[i] / 4 * r.vertices[v][c];
    Image warped = space.warp_texture(faces[i], i == 0);
    ASSERT_EQ(warped.pixels.size(), texels.size());
    for (std::size_t k = 0; k < texels.size(); ++k) texels[k] += opt.weights[i] / 4 * warped.pixels[k];
  }
  for (std::size_t v = 0; v < sum.size(); ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(sum[v][c], whole.vertices[v][c], 1e-12);
  Image avg{space.texture_width(), space.texture_height(), space.texture_channels(), {}};
  for (double t : texels) avg.pixels.push_back(std::uint8_t(std::lrint(t)));
  Image tex = space.to_composite_uv(std::move(avg));
  for (std::size_t k = 0; k < tex.pixels.size(); ++k) EXPECT_LE(std::abs(int(tex.pixels[k]) - int(whole.texture.pixels[k])), 1);
  std::vector<Vec3> lm = space.landmarks_on(sum);
  for (std::size_t k = 0; k < lm.size(); ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(lm[k][c], whole.landmarks[k][c], 1e-9);
  FaceScan fewer = faces[1];
  fewer.landmarks.pop_back();
  EXPECT_THROW(space.check(fewer), InputError);
}

TEST(FaceComposite, HolesAreTheLoopsBesideTheBorderAndFillFromTheirRims) {
  FaceScan whole = grid_face(24, 0.4, 0.1), holed = whole;
  holed.faces.clear(), holed.corner_uvs.clear();
  for (std::size_t f = 0; f < whole.faces.size(); ++f) {
    double x = 0, y = 0;
    for (int v : whole.faces[f]) x += whole.vertices[v][0] / 3, y += whole.vertices[v][1] / 3;
    if (std::hypot(x - 0.3, y + 0.1) < 0.25) continue;  // between the landmarks: a hole
    holed.faces.push_back(whole.faces[f]), holed.corner_uvs.push_back(whole.corner_uvs[f]);
  }
  std::vector<detail::BoundaryLoop> loops = detail::boundary_loops(holed), holes = detail::hole_loops(holed);
  ASSERT_EQ(loops.size(), 2u);
  ASSERT_EQ(holes.size(), 1u);
  EXPECT_LT(holes[0].length, 0.5 * std::max(loops[0].length, loops[1].length));
  EXPECT_EQ(holes[0].uvs.size(), holes[0].vertices.size());
  std::vector<Vec2> ring;
  for (int v : holes[0].vertices) ring.push_back({holed.vertices[v][0], holed.vertices[v][1]});
  std::vector<char> in = detail::inside_any({{0.3, -0.1}, {-0.8, -0.8}}, {ring});
  EXPECT_TRUE(in[0]);
  EXPECT_FALSE(in[1]);
  // The holed face against the whole one: the supermesh is found everywhere but in the hole,
  // and the hole's fill lies near the surface that was cut away.
  CompositeOptions opt;
  opt.texture = false;
  CompositeResult r = composite({whole, holed}, kSegments, nullptr, opt);
  EXPECT_EQ(r.in_holes[0], 0.0);
  EXPECT_GT(r.in_holes[1], 0.02);
  double worst = 0;
  for (std::size_t v = 0; v < whole.vertices.size(); ++v)
    for (int c = 0; c < 3; ++c) worst = std::max(worst, std::abs(r.remeshed[1][v][c] - whole.vertices[v][c]));
  EXPECT_LT(worst, 0.02);  // of a face 2 wide
}

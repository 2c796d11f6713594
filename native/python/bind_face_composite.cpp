#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <cstring>
#include <optional>

#include "bindings.hpp"
#include "coremorph/errors.hpp"
#include "coremorph/face_composite.hpp"
#include "coremorph/image_io.hpp"

namespace coremorph {
namespace {

using U8Array = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>;

Image to_image(const U8Array& a, const std::string& what) {
  if (a.ndim() != 3 || (a.shape(2) != 3 && a.shape(2) != 4) || a.shape(0) < 1 || a.shape(1) < 1)
    throw InputError(what + " must be an (H, W, 3|4) uint8 array");
  Image img{int(a.shape(1)), int(a.shape(0)), int(a.shape(2)), {}};
  img.pixels.assign(a.data(), a.data() + a.size());
  return img;
}

// Hands the pixels to numpy without a copy: large frames cost page faults to copy.
py::array_t<std::uint8_t> from_image(Image&& img) {
  auto* pixels = new std::vector<std::uint8_t>(std::move(img.pixels));
  py::capsule owner(pixels, [](void* p) { delete static_cast<std::vector<std::uint8_t>*>(p); });
  return py::array_t<std::uint8_t>({py::ssize_t(img.height), py::ssize_t(img.width), py::ssize_t(img.channels)},
                                   pixels->data(), owner);
}

// A face: dict with vertices (V,3), triangles (F,3), UVs per corner (F,3,2) or per vertex
// (V,2) (gathered here, not in numpy: a frame-sized temporary less), image, landmarks (L,3).
FaceScan to_face(const py::dict& d, const std::string& what) {
  FaceScan f;
  f.vertices = to_vec3(d["vertices"].cast<DoubleArray>(), what + " vertices");
  IndexArray tri = d["triangles"].cast<IndexArray>();
  f.faces = to_triangles(tri, f.vertices.size(), what);
  DoubleArray uv = d["corner_uvs"].cast<DoubleArray>();
  f.corner_uvs.reserve(f.faces.size());
  if (uv.ndim() == 2 && uv.shape(0) == py::ssize_t(f.vertices.size()) && uv.shape(1) == 2) {
    auto u = uv.unchecked<2>();
    for (const Tri& t : f.faces)
      f.corner_uvs.push_back({Vec2{u(t[0], 0), u(t[0], 1)}, Vec2{u(t[1], 0), u(t[1], 1)}, Vec2{u(t[2], 0), u(t[2], 1)}});
  } else if (uv.ndim() == 3 && uv.shape(0) == tri.shape(0) && uv.shape(1) == 3 && uv.shape(2) == 2) {
    auto u = uv.unchecked<3>();
    for (py::ssize_t i = 0; i < uv.shape(0); ++i)
      f.corner_uvs.push_back({Vec2{u(i, 0, 0), u(i, 0, 1)}, Vec2{u(i, 1, 0), u(i, 1, 1)}, Vec2{u(i, 2, 0), u(i, 2, 1)}});
  } else {
    throw InputError(what + " UVs must be (F, 3, 2) per corner or (V, 2) per vertex");
  }
  if (d.contains("image") && !d["image"].is_none()) f.image = to_image(d["image"].cast<U8Array>(), what + " image");
  f.landmarks = to_vec3(d["landmarks"].cast<DoubleArray>(), what + " landmarks");
  return f;
}

py::array_t<double> from_corner_uvs(const std::vector<CornerUVs>& uvs) {
  py::array_t<double> uv({py::ssize_t(uvs.size()), py::ssize_t(3), py::ssize_t(2)});
  std::memcpy(uv.mutable_data(), uvs.data(), uvs.size() * sizeof(CornerUVs));
  return uv;
}

// The composite's options as a class with named fields: one keyword object instead of eight
// positional arguments, shared by composite() and CompositeSpace; its defaults are the struct's.
void bind_composite_options(py::module_& m) {
  using Triple = std::array<double, 3>;
  const CompositeOptions d;
  py::class_<CompositeOptions>(m, "CompositeOptions",
                               "How a composite is made (progress aside); every field is a keyword of the constructor.")
      .def(py::init([](int reference, std::vector<double> weights, Triple warp, std::optional<Triple> view_direction,
                       bool texture, std::array<int, 2> texture_size) {
             CompositeOptions o;
             o.reference = reference;
             o.weights = std::move(weights);
             o.warp = {warp[0], warp[1], warp[2]};
             if (view_direction) o.view_direction = Vec3{(*view_direction)[0], (*view_direction)[1], (*view_direction)[2]};
             o.texture = texture;
             o.texture_width = texture_size[0], o.texture_height = texture_size[1];
             return o;
           }),
           py::kw_only(), py::arg("reference") = d.reference, py::arg("weights") = d.weights,
           py::arg("warp") = Triple{d.warp.a, d.warp.b, d.warp.p}, py::arg("view_direction") = py::none(),
           py::arg("texture") = d.texture, py::arg("texture_size") = std::array<int, 2>{d.texture_width, d.texture_height})
      .def_readwrite("reference", &CompositeOptions::reference, "The face whose layout, image size and frame are kept.")
      .def_readwrite("weights", &CompositeOptions::weights, "One per face (sum > 0), or empty for equal weights.")
      .def_property("warp", [](const CompositeOptions& o) { return py::make_tuple(o.warp.a, o.warp.b, o.warp.p); },
                    [](CompositeOptions& o, Triple w) { o.warp = {w[0], w[1], w[2]}; },
                    "Beier–Neely (a, b, p), a relative to the landmarks' extent.")
      .def_property("view_direction", [](const CompositeOptions& o) -> py::object {
                      if (!o.view_direction) return py::none();
                      return py::make_tuple((*o.view_direction)[0], (*o.view_direction)[1], (*o.view_direction)[2]);
                    },
                    [](CompositeOptions& o, std::optional<Triple> v) {
                      o.view_direction = v ? std::optional<Vec3>(Vec3{(*v)[0], (*v)[1], (*v)[2]}) : std::nullopt;
                    },
                    "(x, y, z) toward the viewer, or None: from the landmarks.")
      .def_readwrite("texture", &CompositeOptions::texture, "Whether to average the textures.")
      .def_property("texture_size", [](const CompositeOptions& o) { return py::make_tuple(o.texture_width, o.texture_height); },
                    [](CompositeOptions& o, std::array<int, 2> s) { o.texture_width = s[0], o.texture_height = s[1]; },
                    "(width, height) of the composite texture; (0, 0): the reference image's.");
}

py::dict composite_dict(CompositeResult&& r, bool texture) {
  py::dict out;
  out["vertices"] = from_vec3(r.vertices);
  out["supermesh_vertices"] = from_vec3(r.supermesh_vertices);
  out["triangles"] = from_triangles(r.faces);
  out["corner_uvs"] = from_corner_uvs(r.corner_uvs);
  out["texture"] = texture ? py::object(from_image(std::move(r.texture))) : py::object(py::none());
  py::list remeshed, aligned, warped;
  for (const auto& v : r.remeshed) remeshed.append(from_vec3(v));
  for (const auto& v : r.aligned_landmarks) aligned.append(from_vec3(v));
  for (auto& img : r.warped_textures) warped.append(from_image(std::move(img)));
  out["remeshed"] = remeshed;
  out["aligned_landmarks"] = aligned;
  out["warped_textures"] = warped;
  out["landmarks"] = from_vec3(r.landmarks);
  out["placed"] = r.placed;
  out["in_holes"] = r.in_holes;
  out["coverage"] = py::array_t<double>(py::ssize_t(r.coverage.size()), r.coverage.data());
  out["sphere_flipped"] = r.sphere_flipped;
  out["sphere_distortion"] = r.sphere_distortion;
  return out;
}

py::dict space_face(const CompositeSpace& space, const py::dict& face, bool is_reference, bool texture) {
  FaceScan scan = to_face(face, "face");  // converted once for both steps (its image is frame-sized)
  CompositeSpace::Remeshed r;
  Image warped;
  std::vector<std::uint8_t> coverage;
  {
    py::gil_scoped_release release;
    space.check(scan);
    r = space.remesh(scan, is_reference);
    if (texture) warped = space.warp_texture(scan, is_reference, &coverage);
  }
  py::dict out;
  out["vertices"] = from_vec3(r.vertices);
  out["aligned"] = from_vec3(r.aligned_landmarks);
  out["placed"] = r.placed;
  out["in_holes"] = r.in_holes;
  py::array_t<bool> on_scan(py::ssize_t(r.on_scan.size()));
  std::copy(r.on_scan.begin(), r.on_scan.end(), on_scan.mutable_data());
  out["on_scan"] = on_scan;
  out["warped"] = texture ? py::object(from_image(std::move(warped))) : py::object(py::none());
  if (coverage.empty()) {
    out["coverage"] = py::none();
  } else {
    const int h = space.texture_height(), w = space.texture_width();
    out["coverage"] = from_image(Image{w, h, 1, std::move(coverage)}).attr("reshape")(h, w);  // no copy
  }
  return out;
}

// Warps, UV fields, similarities and image files: the pieces a composite is made of.
void bind_image_warps(py::module_& m) {
  m.def("warp_image", [](const U8Array& img, const std::vector<std::array<double, 4>>& src,
                         const std::vector<std::array<double, 4>>& dst, int width, int height,
                         std::array<double, 3> warp, int field_step) {
    auto segs = [](const std::vector<std::array<double, 4>>& s) {
      std::vector<Segment> out;
      for (auto& a : s) out.push_back({{a[0], a[1]}, {a[2], a[3]}});
      return out;
    };
    Image in = to_image(img, "image");
    Image out;
    {
      py::gil_scoped_release release;
      out = warp_image(in, segs(src), segs(dst), width, height, {warp[0], warp[1], warp[2]}, field_step);
    }
    return from_image(std::move(out));
  }, py::arg("image"), py::arg("src_segments"), py::arg("dst_segments"), py::kw_only(), py::arg("width"), py::arg("height"),
     py::arg("warp") = std::array<double, 3>{WarpParams{}.a, WarpParams{}.b, WarpParams{}.p}, py::arg("field_step") = 0,
     "Beier–Neely reverse-mapping warp; segments (x0,y0,x1,y1) in pixels.");

  m.def("warp_image_triangles", [](const U8Array& img, const DoubleArray& src, const DoubleArray& dst,
                                   const IndexArray& triangles, int width, int height) {
    Image in = to_image(img, "image");
    std::vector<Vec2> s = to_vec2(src, "source points"), d = to_vec2(dst, "target points");
    std::vector<Tri> t = to_triangles(triangles, d.size(), "warp");
    Image out;
    {
      py::gil_scoped_release release;
      out = warp_image_triangles(in, s, d, t, width, height);
    }
    return from_image(std::move(out));
  }, py::arg("image"), py::arg("src_points"), py::arg("dst_points"), py::arg("triangles"), py::kw_only(),
     py::arg("width"), py::arg("height"), "Piecewise-affine warp; points (N,2) in pixels, triangles (T,3) on the target points.");

  m.def("vertex_field_in_uv", [](const IndexArray& triangles, const DoubleArray& corner_uvs, const DoubleArray& values,
                                 int width, int height) {
    if (values.ndim() != 1 && values.ndim() != 2) throw InputError("UV field values must be (V,) or (V, k)");
    const std::size_t nv = std::size_t(values.shape(0)), k = values.ndim() == 2 ? std::size_t(values.shape(1)) : 1;
    std::vector<Tri> t = to_triangles(triangles, nv, "UV field");
    if (corner_uvs.ndim() != 3 || corner_uvs.shape(0) != py::ssize_t(t.size()) || corner_uvs.shape(1) != 3 || corner_uvs.shape(2) != 2)
      throw InputError("UV field corner UVs must be (F, 3, 2) for " + std::to_string(t.size()) + " triangles");
    std::vector<CornerUVs> uv(t.size());
    std::memcpy(uv.data(), corner_uvs.data(), uv.size() * sizeof(CornerUVs));
    std::vector<double> v(values.data(), values.data() + values.size());
    std::vector<float> out;
    {
      py::gil_scoped_release release;
      out = vertex_field_in_uv(t, uv, v, k, width, height);
    }
    std::vector<py::ssize_t> shape{py::ssize_t(height), py::ssize_t(width)};
    if (values.ndim() == 2) shape.push_back(py::ssize_t(k));
    py::array_t<float> a(shape);
    std::memcpy(a.mutable_data(), out.data(), out.size() * sizeof(float));
    return a;
  }, py::arg("triangles"), py::arg("corner_uvs"), py::arg("values"), py::kw_only(), py::arg("width"), py::arg("height"),
     "Per-vertex values (V,) or (V, k) carried into a (height, width[, k]) float32 texture by corner UVs "
     "(F, 3, 2), top row first; NaN outside every triangle.");

  m.def("similarity", [](const DoubleArray& source, const DoubleArray& target) {
    auto m = similarity(to_vec3(source, "source"), to_vec3(target, "target"));
    py::array_t<double> out({py::ssize_t(3), py::ssize_t(4)});
    std::memcpy(out.mutable_data(), m.data(), sizeof m);
    return out;
  }, py::arg("source"), py::arg("target"), "Umeyama similarity (3, 4) [sR | t] taking points source (N,3) onto target (N,3).");

  m.def("read_image", [](const std::string& path) {
    Image img;
    {
      py::gil_scoped_release release;
      img = read_image(path);
    }
    return from_image(std::move(img));
  }, py::arg("path"), "An image file (PNG, JPEG, BMP, TGA …) as (H, W, 3|4) uint8 RGB(A).");

  m.def("write_image", [](const std::string& path, const U8Array& a) {
    Image img = to_image(a, "image");
    py::gil_scoped_release release;
    write_image(path, img);
  }, py::arg("path"), py::arg("image"), "Writes (H, W, 3|4) uint8 RGB(A) as .png, .jpg, .bmp or .tga.");
}

}  // namespace

void bind_face_composite(py::module_& m) {
  bind_composite_options(m);
  using Segments = std::vector<std::pair<int, int>>;
  m.def("composite", [](const py::list& faces, const Segments& segments, std::optional<py::dict> supermesh,
                        CompositeOptions options, std::optional<py::function> progress) {
    std::vector<FaceScan> scans;
    for (std::size_t i = 0; i < faces.size(); ++i) scans.push_back(to_face(faces[i].cast<py::dict>(), "face " + std::to_string(i)));
    std::optional<FaceScan> super;
    if (supermesh) super = to_face(*supermesh, "supermesh");
    ProgressBridge bridge(std::move(progress));
    options.progress = bridge.callback();
    CompositeResult r;
    bridge.run([&] { r = composite(scans, segments, super ? &*super : nullptr, options); });
    return composite_dict(std::move(r), options.texture);
  }, py::arg("faces"), py::arg("segments"), py::kw_only(), py::arg("supermesh") = py::none(),
     py::arg_v("options", CompositeOptions{}, "CompositeOptions()"), py::arg("progress") = py::none(),
     "The weighted average of face dicts in the supermesh's topology (default: the reference's), as a dict.");

  // The composite's frame, for faces that stream through it one at a time (face_stream.py).
  py::class_<CompositeSpace>(m, "CompositeSpace", "A composite's fixed frame: faces go through it one at a time.")
      .def(py::init([](const py::dict& reference, const Segments& segments, std::optional<py::dict> supermesh,
                       const CompositeOptions& options) {
             FaceScan ref = to_face(reference, "face " + std::to_string(options.reference));
             std::optional<FaceScan> super;
             if (supermesh) super = to_face(*supermesh, "supermesh");
             py::gil_scoped_release release;
             return std::make_unique<CompositeSpace>(ref, segments, super ? &*super : nullptr, options);
           }),
           py::arg("reference"), py::arg("segments"), py::kw_only(), py::arg("supermesh") = py::none(),
           py::arg_v("options", CompositeOptions{}, "CompositeOptions()"),
           "The frame of the reference face dict (options.reference is its index, for messages).")
      .def("face", &space_face, py::arg("face"), py::kw_only(), py::arg("is_reference"), py::arg("texture"),
           "{vertices (V,3) in supermesh topology, aligned landmarks (L,3), placed and in_holes shares, "
           "on_scan (V,) bool, warped: the image in the reference's UV space (H,W,C) uint8 or None, coverage: "
           "(H,W) uint8 of a face with holes (0 in them) or None}.")
      .def("average_texture", [](const CompositeSpace& space, const py::array_t<float, py::array::c_style | py::array::forcecast>& sum,
                                 std::optional<py::array_t<float, py::array::c_style | py::array::forcecast>> texel_weight,
                                 double weight) {
             std::vector<float> s(sum.data(), sum.data() + sum.size()), tw;
             if (texel_weight) tw.assign(texel_weight->data(), texel_weight->data() + texel_weight->size());
             Image out;
             {
               py::gil_scoped_release release;
               out = space.average_texture(s, tw, weight);
             }
             return from_image(std::move(out));
           }, py::arg("sum"), py::arg("texel_weight"), py::kw_only(), py::arg("weight"),
           "The average texture (H,W,C) uint8 in the reference's UV space from Σ w·c·image (H,W,C) float32 and "
           "Σ w·c (H,W) or None (every texel weighs `weight`); texels no face covers are inpainted.")
      .def("landmarks_on", [](const CompositeSpace& space, const DoubleArray& vertices) {
             return from_vec3(space.landmarks_on(to_vec3(vertices, "vertices")));
           }, py::arg("vertices"), "The template's landmarks (L,3) on supermesh-topology vertices (V,3).")
      .def("to_composite_uv", [](const CompositeSpace& space, const U8Array& image) {
             Image img = to_image(image, "texture");
             Image out;
             {
               py::gil_scoped_release release;
               out = space.to_composite_uv(std::move(img));
             }
             return from_image(std::move(out));
           }, py::arg("image"), "An image in the reference's UV space (a warped texture or the average) carried "
              "into the composite's, the supermesh's.")
      .def_property_readonly("supermesh_vertices", [](const CompositeSpace& s) { return from_vec3(s.supermesh_vertices()); })
      .def_property_readonly("triangles", [](const CompositeSpace& s) { return from_triangles(s.faces()); })
      .def_property_readonly("corner_uvs", [](const CompositeSpace& s) { return from_corner_uvs(s.corner_uvs()); })
      .def_property_readonly("texture_shape", [](const CompositeSpace& s) {
        return py::make_tuple(s.texture_height(), s.texture_width(), s.texture_channels());
      });
  bind_image_warps(m);
}

}  // namespace coremorph

#pragma once
// Corefinement's bounding boxes, numbered in the order they are made instead of by address.
//
// CGAL 5.5's corefinement (Corefinement/intersection_impl.h, intersection_callbacks.h) puts a
// Surface_mesh's face boxes and edge boxes in two vectors, with ids from the boxes' addresses
// (ID_FROM_BOX_ADDRESS). box_intersection_d breaks ties between equal coordinates by id, so
// where a face box and an edge box start at the same coordinate (shared vertices, axis-aligned
// primitives) the order of the intersections it reports follows the two vectors' heap
// addresses. That order becomes the order of the intersection points, and so the order in
// which each split face's constrained Delaunay triangulation inserts them: with cocircular
// points, another triangulation. The same pair then gave other faces from one call to the
// next. CGAL has no parameter for the policy, so this specialisation gives those boxes
// construction-order ids (CGAL's own ID_EXPLICIT counter); boxes are made in face and edge
// order, so the tie-break is the same in every run.
//
// It must be seen before corefinement is instantiated, in every translation unit: include
// it through cgal_surface.hpp, never corefinement.h without it.
#include <CGAL/Box_intersection_d/Box_with_info_d.h>
#include <CGAL/Surface_mesh.h>

namespace CGAL::Box_intersection_d {

template <>
class Box_with_info_d<double, 3, SM_Halfedge_index, ID_FROM_BOX_ADDRESS> : public Box_d<double, 3, ID_EXPLICIT> {
 public:
  using Base = Box_d<double, 3, ID_EXPLICIT>;
  using NT = double;
  using Info = SM_Halfedge_index;

  Box_with_info_d() {}
  Box_with_info_d(Info h) : m_info(h) {}
  Box_with_info_d(bool complete, Info h) : Base(complete), m_info(h) {}
  Box_with_info_d(NT l[3], NT h[3], Info n) : Base(l, h), m_info(n) {}
  Box_with_info_d(const Bbox_3& b, Info h) : Base(b), m_info(h) {}

  Info info() const { return m_info; }

 protected:
  Info m_info;
};

}  // namespace CGAL::Box_intersection_d

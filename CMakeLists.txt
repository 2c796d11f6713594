cmake_minimum_required(VERSION 3.18)
project(coremorph VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(COREMORPH_PYTHON "Build the _native Python module" ON)
option(COREMORPH_TESTS "Build the GoogleTest suite" ON)
option(COREMORPH_FUZZ "Build the libFuzzer targets (needs clang; scripts/fuzz.sh)" OFF)

find_package(CGAL 5.5 REQUIRED)
# TetGen (Debian: libtet*-dev) tetrahedralises the parts of 3D harmonic growth. It ships no
# CMake config: header and library are found by name.
find_path(TETGEN_INCLUDE_DIR tetgen.h REQUIRED)
find_library(TETGEN_LIBRARY NAMES tet tetgen REQUIRED)
add_library(TetGen::TetGen UNKNOWN IMPORTED)
set_target_properties(TetGen::TetGen PROPERTIES IMPORTED_LOCATION ${TETGEN_LIBRARY} INTERFACE_INCLUDE_DIRECTORIES ${TETGEN_INCLUDE_DIR})
# No version in the call: Eigen 5's config accepts only requests for major version 5, and a
# range 3.4...5 is refused by Eigen 3.4's same-major check.
find_package(Eigen3 REQUIRED NO_MODULE)
if(Eigen3_VERSION VERSION_LESS 3.4)
  message(FATAL_ERROR "coremorph needs Eigen 3.4 or newer, found ${Eigen3_VERSION}")
endif()
find_package(Threads REQUIRED)
# Only the modules the code uses (image files go through stb, header-only): imgcodecs alone
# would bring some 170 shared libraries into the add-on's package.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc photo)
find_path(STB_INCLUDE_DIR stb/stb_image.h REQUIRED)  # Debian: libstb-dev

# The library: every source is listed by hand (no GLOB), CGAL stays inside native/src.
add_library(coremorph_core STATIC
  native/src/growth_options.cpp
  native/src/polygon_morph.cpp
  native/src/region_morph.cpp
  native/src/detail/region_mesh.cpp
  native/src/detail/region_cut.cpp
  native/src/detail/region_lattice.cpp
  native/src/detail/region_parts.cpp
  native/src/detail/region_pockets.cpp
  native/src/detail/region_tracks.cpp
  native/src/detail/thread_pool.cpp
  native/src/detail/marching_distance.cpp
  native/src/detail/polygon_core.cpp
  native/src/detail/segment_grid.cpp
  native/src/detail/part_tracks.cpp
  native/src/detail/vertex_track.cpp
  native/src/detail/part_mesh.cpp
  native/src/detail/harmonic_part.cpp
  native/src/detail/harmonic_field.cpp
  native/src/detail/harmonic_fronts.cpp
  native/src/detail/chain_thinning.cpp
  native/src/mesh_morph.cpp
  native/src/mesh_io.cpp
  native/src/detail/mesh_text.cpp
  native/src/detail/ply_reader.cpp
  native/src/mesh_queries.cpp
  native/src/detail/mesh_cgal.cpp
  native/src/detail/mesh_validation.cpp
  native/src/detail/winding_number.cpp
  native/src/detail/piece_tracks.cpp
  native/src/detail/solid_growth.cpp
  native/src/detail/solid_parts.cpp
  native/src/detail/close_points.cpp
  native/src/detail/skin_distance.cpp
  native/src/detail/interior_lattice.cpp
  native/src/detail/solid_field.cpp
  native/src/detail/solid_tracks.cpp
  native/src/detail/tet_inside.cpp
  native/src/detail/tet_mesher.cpp
  native/src/detail/logit_field.cpp
  native/src/face_composite.cpp
  native/src/composite_space.cpp
  native/src/detail/face_alignment.cpp
  native/src/detail/supermesh_remesh.cpp
  native/src/detail/scan_holes.cpp
  native/src/detail/face_inputs.cpp
  native/src/detail/closed_composite.cpp
  native/src/image_warp.cpp
  native/src/image_io.cpp
  native/src/silhouette.cpp
  native/src/face_space.cpp
  native/src/sphere_domain.cpp
  native/src/point_queries.cpp
  native/src/detail/point_search.cpp
)
target_include_directories(coremorph_core
  PUBLIC native/include
  PRIVATE native/src)
target_include_directories(coremorph_core SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_include_directories(coremorph_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(coremorph_core PUBLIC Eigen3::Eigen Threads::Threads ${OpenCV_LIBS} PRIVATE CGAL::CGAL TetGen::TetGen)
target_compile_options(coremorph_core PRIVATE -Wall -Wextra)
# CGAL's interval filters need the rounding mode honoured, and template
# code that several translation units share is linked once: so every one gets the flag.
target_compile_options(coremorph_core PRIVATE -frounding-math)

if(COREMORPH_PYTHON)
  set(PYBIND11_FINDPYTHON ON)
  # Any CPython from 3.11 (Blender 4.2-5.0, Debian 12) to 3.14 (sid); the module's ABI is
  # that of the interpreter found (the preset names /usr/bin/python3).
  find_package(Python 3.11 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  pybind11_add_module(_native
    native/python/module.cpp
    native/python/array_convert.cpp
    native/python/bind_polygon_morph.cpp
    native/python/bind_region_morph.cpp
    native/python/bind_mesh_morph.cpp
    native/python/bind_face_composite.cpp
    native/python/bind_face_space.cpp
    native/python/bind_point_queries.cpp
    native/python/keyword_check.cpp)
  target_link_libraries(_native PRIVATE coremorph_core)
  # The sanitizer build puts its module elsewhere, so that it never replaces the add-on's.
  set(COREMORPH_MODULE_DIR ${CMAKE_SOURCE_DIR}/addon/coremorph CACHE PATH "Where _native is written")
  set_target_properties(_native PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${COREMORPH_MODULE_DIR})
endif()

if(COREMORPH_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  add_executable(coremorph_tests
    native/tests/test_polygon_morph.cpp
    native/tests/test_mesh_morph.cpp
    native/tests/test_face_composite.cpp
    native/tests/test_face_space.cpp
    native/tests/test_sphere_domain.cpp
    native/tests/test_harmonic.cpp
    native/tests/test_region_morph.cpp
    native/tests/test_region_cut.cpp
    native/tests/test_parallel.cpp
    native/tests/test_solid_growth.cpp
    native/tests/test_tet_mesher.cpp)
  target_link_libraries(coremorph_tests PRIVATE coremorph_core GTest::gtest_main)
  target_include_directories(coremorph_tests PRIVATE native/src native/testing)  # detail headers; test inputs
  include(GoogleTest)
  gtest_discover_tests(coremorph_tests)
endif()

# Fuzz targets (native/fuzz): with COREMORPH_FUZZ they link libFuzzer; in the normal test build
# each one replays its seed corpus and every past finding (native/fuzz/regressions) as a test.
set(COREMORPH_FUZZ_TARGETS polygon_morph polygon_pairs region_morph mesh_morph mesh_pairs mesh_reader face_warp)
if(COREMORPH_FUZZ)
  foreach(target ${COREMORPH_FUZZ_TARGETS})
    add_executable(fuzz_${target} native/fuzz/fuzz_${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE coremorph_core)
    target_include_directories(fuzz_${target} PRIVATE native/testing)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
elseif(COREMORPH_TESTS)
  foreach(target ${COREMORPH_FUZZ_TARGETS})
    add_executable(replay_${target} native/fuzz/fuzz_${target}.cpp native/fuzz/replay_main.cpp)
    target_link_libraries(replay_${target} PRIVATE coremorph_core)
    target_include_directories(replay_${target} PRIVATE native/testing)
    set(inputs ${CMAKE_SOURCE_DIR}/native/fuzz/corpus/${target})
    if(EXISTS ${CMAKE_SOURCE_DIR}/native/fuzz/regressions/${target})
      list(APPEND inputs ${CMAKE_SOURCE_DIR}/native/fuzz/regressions/${target})
    endif()
    add_test(NAME FuzzReplay.${target} COMMAND replay_${target} ${inputs})
  endforeach()
endif()

file(GLOB_RECURSE GRASPQ_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(graspq STATIC ${GRASPQ_SOURCES})
add_library(graspq::graspq ALIAS graspq)
graspq_unity_build(graspq)
target_include_directories(graspq PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The headers use C++20 (designated initializers, concepts): consumers compile with at least that.
target_compile_features(graspq PUBLIC cxx_std_20)
# CGAL (AABB tree for closest points and ray casts) is included by mesh/closest_point.cpp only.
find_package(CGAL REQUIRED)
# simdjson parses the lines of grasp files (src/grasp/grasp_file.cpp; nlohmann-json stays the
# reference and gives the error messages).
find_package(simdjson REQUIRED)
target_link_libraries(graspq
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Qhull::qhullcpp Qhull::qhull_r assimp::assimp TBB::tbb Threads::Threads CGAL::CGAL simdjson::simdjson
          $<BUILD_INTERFACE:graspq_build_flags>)
set_target_properties(graspq PROPERTIES POSITION_INDEPENDENT_CODE ON)
# Debian's libqhullcpp 2020.2 headers use template-ids on constructors, which C++20 rejects; the
# files that include them are compiled as C++17 (its own header is C++17-clean).
set_source_files_properties(hull/convex_hull.cpp metrics/gws_volume.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

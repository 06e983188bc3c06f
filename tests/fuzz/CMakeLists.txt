# libFuzzer harnesses (docs/inputs.md, scripts/fuzz.sh): clang only. scripts/fuzz.sh configures a
# build of its own (build-fuzz) with everything instrumented for coverage, ASan and UBSan.
option(GRASPQ_BUILD_FUZZERS "Build the libFuzzer harnesses of tests/fuzz (clang only)" OFF)
if(NOT GRASPQ_BUILD_FUZZERS)
  return()
endif()
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "GRASPQ_BUILD_FUZZERS needs clang (libFuzzer): configure with CXX=clang++")
endif()

# The harnesses link a static library of their own made of the library's sources, instrumented
# like them (Debian's clang 14 compiles every one).
file(GLOB_RECURSE fuzz_library_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.cpp)
add_library(graspq_fuzz_library STATIC ${fuzz_library_sources})
target_include_directories(graspq_fuzz_library PUBLIC ${PROJECT_SOURCE_DIR}/include)
find_package(CGAL REQUIRED)
find_package(simdjson REQUIRED)
target_link_libraries(graspq_fuzz_library
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Qhull::qhullcpp Qhull::qhull_r assimp::assimp TBB::tbb Threads::Threads CGAL::CGAL simdjson::simdjson)
set_source_files_properties(${PROJECT_SOURCE_DIR}/src/hull/convex_hull.cpp PROPERTIES COMPILE_OPTIONS "-std=c++17")

foreach(harness off stl obj ply grasp_line task_wrench evaluate)
  add_executable(fuzz_${harness} fuzz_${harness}.cpp)
  target_link_libraries(fuzz_${harness} PRIVATE graspq_fuzz_library)
  target_compile_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${harness} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()

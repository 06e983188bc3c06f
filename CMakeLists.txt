cmake_minimum_required(VERSION 3.22)
# The one version of graspq: it reaches `graspq --version` (GRASPQ_VERSION), the CMake package
# (graspqConfigVersion.cmake), graspq.__version__ (the extension module) and the Python
# distribution (setup.py reads it from this line).
project(graspq VERSION 0.1.0 LANGUAGES CXX)

option(GRASPQ_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GRASPQ_BUILD_APPS "Build the graspq command-line tool" ON)
option(GRASPQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GRASPQ_INSTALL "Generate the install rules and the CMake package graspq::" ON)
option(GRASPQ_PRECOMPILE_HEADERS "Precompile the common headers of the tests, the command line and the Python module (a faster build)" ON)
# A unity build: each target's sources compiled in batches of 8 files, so that the headers and the
# templates they share (Eigen, GoogleTest, CLI11, pybind11) are parsed and instantiated once a
# batch instead of once a file. A fresh build takes about half the CPU time (README.md,
# "Development"); OFF recompiles only the edited file, which suits editing one file at a time.
option(GRASPQ_UNITY_BUILD "Compile each target's sources in batches of 8 files (a faster fresh build)" ON)
function(graspq_unity_build target)
  if(GRASPQ_UNITY_BUILD)
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
  endif()
endfunction()
# For builds of the Python module alone (setup.py, tests/packaging/pip_install_test.sh): link the
# libgraspq of an installed CMake package (CMAKE_PREFIX_PATH) instead of compiling src/ again.
option(GRASPQ_USE_INSTALLED_LIBRARY "Use an installed graspq package instead of building src/" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Compile flags are scoped to graspq's own targets (a project that adds graspq as a subdirectory
# keeps its own flags): each target links graspq_build_flags PRIVATE, through $<BUILD_INTERFACE>
# so that nothing of it reaches the installed package.
add_library(graspq_build_flags INTERFACE)
target_compile_options(graspq_build_flags INTERFACE -Wall -Wextra -Wpedantic)
if(GRASPQ_SANITIZE)
  target_compile_options(graspq_build_flags INTERFACE
    -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(graspq_build_flags INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Qhull REQUIRED)
find_package(assimp REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)

if(GRASPQ_USE_INSTALLED_LIBRARY)
  find_package(graspq ${PROJECT_VERSION} EXACT CONFIG REQUIRED)
  set(GRASPQ_INSTALL OFF)
else()
  add_subdirectory(src)
  add_subdirectory(tests/fuzz)  # libFuzzer harnesses: only with GRASPQ_BUILD_FUZZERS=ON (clang), scripts/fuzz.sh
endif()
if(GRASPQ_BUILD_APPS)
  find_package(CLI11 REQUIRED)
  add_subdirectory(apps/graspq)
endif()
# Benchmarks are not a build option: `graspq bench` runs every method side by side on the same
# grasps, checks that they agree and reports time per grasp; scripts/benchmarks.sh runs it on
# data/meshes and writes docs/benchmarks.md.
# Python bindings (python/, docs/python.md): ON by default when Python >= 3.11 with its development
# files and pybind11 are found (Debian: python3-dev, pybind11-dev), OFF with the sanitizers (an
# ASan module cannot be imported into a plain interpreter). Debian's /usr/bin/python3 (which has
# python3-numpy and python3-matplotlib) is preferred over any other python3 on PATH.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
if(GRASPQ_BUILD_TESTS)
  enable_testing()
endif()
find_package(Python 3.11 COMPONENTS Interpreter Development.Module)
if(Python_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
if(Python_FOUND AND pybind11_FOUND AND NOT GRASPQ_SANITIZE)
  option(GRASPQ_BUILD_PYTHON "Build the Python bindings (python/)" ON)
else()
  option(GRASPQ_BUILD_PYTHON "Build the Python bindings (python/)" OFF)
endif()
if(GRASPQ_BUILD_PYTHON)
  add_subdirectory(python)
endif()
# After python/: tests/ registers the pip test only when GRASPQ_BUILD_PYTHON is known to be ON.
if(GRASPQ_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# The viewer (graspq view, graspq.view): three.js from npm bundled into graspq (web/); after tests/,
# whose suite links its page writer.
add_subdirectory(web)

# The CMake package (README.md, "Install"): cmake --install BUILD --prefix P installs the static
# library, its headers, the graspq executable and P/lib/cmake/graspq, so that a consumer writes
#   find_package(graspq REQUIRED)  target_link_libraries(app PRIVATE graspq::graspq)
if(GRASPQ_INSTALL)
  include(CMakePackageConfigHelpers)
  set(GRASPQ_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/graspq)
  set(GRASPQ_INSTALLED_TARGETS graspq)
  if(TARGET graspq_cli)
    list(APPEND GRASPQ_INSTALLED_TARGETS graspq_cli)
  endif()
  install(TARGETS ${GRASPQ_INSTALLED_TARGETS} EXPORT graspqTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/graspq DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  install(EXPORT graspqTargets NAMESPACE graspq:: DESTINATION ${GRASPQ_INSTALL_CMAKEDIR})
  configure_package_config_file(cmake/graspqConfig.cmake.in ${PROJECT_BINARY_DIR}/graspqConfig.cmake
    INSTALL_DESTINATION ${GRASPQ_INSTALL_CMAKEDIR})
  # 0.x: a consumer asking for 0.1 gets any 0.1.z, not 0.2.
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/graspqConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/graspqConfig.cmake ${PROJECT_BINARY_DIR}/graspqConfigVersion.cmake
    DESTINATION ${GRASPQ_INSTALL_CMAKEDIR})
endif()

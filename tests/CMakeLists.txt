file(GLOB_RECURSE GRASPQ_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB GRASPQ_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(GLPK IMPORTED_TARGET glpk)
if(NOT GLPK_FOUND)
  # Debian's libglpk-dev ships no pkg-config file: find the header and library directly.
  find_path(GLPK_INCLUDE_DIR glpk.h REQUIRED)
  find_library(GLPK_LIBRARY glpk REQUIRED)
  add_library(glpk_imported UNKNOWN IMPORTED)
  set_target_properties(glpk_imported PROPERTIES IMPORTED_LOCATION ${GLPK_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${GLPK_INCLUDE_DIR})
  set(GLPK_TARGET glpk_imported)
else()
  set(GLPK_TARGET PkgConfig::GLPK)
endif()

add_executable(graspq_tests ${GRASPQ_TEST_SOURCES} ${GRASPQ_TEST_SUPPORT})
graspq_unity_build(graspq_tests)
target_include_directories(graspq_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspq_tests PRIVATE graspq::graspq Qhull::qhullcpp Qhull::qhull_r
  ${GLPK_TARGET} GTest::gtest GTest::gtest_main $<BUILD_INTERFACE:graspq_build_flags>)
# The test code is light (the work is in libgraspq, compiled with the build type's flags): at -O1
# it compiles in two thirds of the time of -O3 and the suite takes the same CPU time to run.
target_compile_options(graspq_tests PRIVATE -O1)
if(GRASPQ_PRECOMPILE_HEADERS)
  # The headers (nearly) every test file includes, parsed once for the target instead of once a
  # file: GoogleTest and nlohmann-json alone were most of each test file's compile time.
  target_precompile_headers(graspq_tests PRIVATE <gtest/gtest.h> <nlohmann/json.hpp> <Eigen/Dense>
    <algorithm> <filesystem> <fstream> <random> <sstream> <string> <vector>)
endif()
target_compile_definitions(graspq_tests PRIVATE
  GRASPQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASPQ_CLI_PATH="$<$<TARGET_EXISTS:graspq_cli>:$<TARGET_FILE:graspq_cli>>")
include(GoogleTest)
gtest_discover_tests(graspq_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The exactness sweep, run by hand (see tests/soak/soak_main.cpp); not registered with CTest.
if(TARGET CLI11::CLI11)
  add_executable(graspq_soak soak/soak_main.cpp support/grasp_sweep.cpp)
  target_include_directories(graspq_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(graspq_soak PRIVATE graspq::graspq CLI11::CLI11 $<BUILD_INTERFACE:graspq_build_flags>)
endif()

# The CMake package (tests/packaging/): install this build into a scratch prefix, build a consumer
# project with find_package(graspq) against it and run it. Not with the sanitizers: an
# ASan-instrumented libgraspq.a does not link into a plain program.
if(GRASPQ_INSTALL AND NOT GRASPQ_SANITIZE)
  add_test(NAME cmake_package COMMAND ${CMAKE_COMMAND}
    -DBUILD_DIR=${PROJECT_BINARY_DIR} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/packaging -DGENERATOR=${CMAKE_GENERATOR}
    -DBUILD_TYPE=$<IF:$<BOOL:${CMAKE_BUILD_TYPE}>,${CMAKE_BUILD_TYPE},Release> -DVERSION=${PROJECT_VERSION}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/consumer_test.cmake)
  set_tests_properties(cmake_package PROPERTIES TIMEOUT 1800)
endif()

# pip (tests/packaging/pip_install_test.sh): `pip install --no-build-isolation --no-index` into a
# venv of Debian's python3, then `import graspq` from another folder prints the project's version.
# The library is linked from this build's install (only the extension module is compiled), which
# keeps the test to about two minutes of CPU time; GRASPQ_PIP_TEST_FULL_BUILD=ON compiles everything as a user's
# `pip install .` does.
option(GRASPQ_PIP_TEST_FULL_BUILD "pip_install test: compile the library again instead of linking this build's" OFF)
if(GRASPQ_INSTALL AND GRASPQ_BUILD_PYTHON AND EXISTS /usr/bin/python3)
  add_test(NAME pip_install COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/packaging/pip_install_test.sh
    ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/pip-install ${PROJECT_VERSION}
    $<$<NOT:$<BOOL:${GRASPQ_PIP_TEST_FULL_BUILD}>>:${PROJECT_BINARY_DIR}>)
  set_tests_properties(pip_install PROPERTIES TIMEOUT 3600)
endif()

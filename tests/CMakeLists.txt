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
target_include_directories(graspq_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(graspq_tests PRIVATE graspq::graspq Qhull::qhullcpp Qhull::qhull_r
  ${GLPK_TARGET} GTest::gtest GTest::gtest_main)
target_compile_definitions(graspq_tests PRIVATE
  GRASPQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GRASPQ_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  GRASPQ_CLI_PATH="$<$<TARGET_EXISTS:graspq_cli>:$<TARGET_FILE:graspq_cli>>")
include(GoogleTest)
gtest_discover_tests(graspq_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The exactness sweep, run by hand (see tests/soak/soak_main.cpp); not registered with CTest.
if(TARGET CLI11::CLI11)
  add_executable(graspq_soak soak/soak_main.cpp support/grasp_sweep.cpp)
  target_include_directories(graspq_soak PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(graspq_soak PRIVATE graspq::graspq CLI11::CLI11)
endif()

# One file per subcommand (main.cpp registers them); new command files are picked up by the glob.
file(GLOB GRASPQ_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(graspq_cli ${GRASPQ_CLI_SOURCES})
graspq_unity_build(graspq_cli)
# Installed as graspq (bin/graspq); in the CMake package it is the imported target graspq::cli.
set_target_properties(graspq_cli PROPERTIES OUTPUT_NAME graspq EXPORT_NAME cli)
target_link_libraries(graspq_cli PRIVATE graspq::graspq CLI11::CLI11 nlohmann_json::nlohmann_json TBB::tbb
  $<BUILD_INTERFACE:graspq_build_flags>)
target_link_libraries(graspq_cli PRIVATE graspq_viewer)  # graspq view (web/CMakeLists.txt)
target_compile_definitions(graspq_cli PRIVATE GRASPQ_VERSION="${PROJECT_VERSION}")

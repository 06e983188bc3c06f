add_executable(graspq_cli main.cpp commands.cpp)
set_target_properties(graspq_cli PROPERTIES OUTPUT_NAME graspq)
target_link_libraries(graspq_cli PRIVATE graspq::graspq CLI11::CLI11 nlohmann_json::nlohmann_json)

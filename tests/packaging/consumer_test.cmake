# The CMake package test (tests/CMakeLists.txt, CTest "cmake_package"): installs the build tree
# into WORK_DIR/prefix, configures and builds tests/packaging/consumer against it with
# find_package(graspq), and runs the consumer on the bundled example. Arguments (-D):
#   BUILD_DIR (graspq's build tree), SOURCE_DIR (the checkout), WORK_DIR (scratch, emptied first),
#   GENERATOR, BUILD_TYPE, VERSION (the project's, which `graspq --version` must print).
foreach(variable BUILD_DIR SOURCE_DIR WORK_DIR GENERATOR BUILD_TYPE VERSION)
  if(NOT DEFINED ${variable})
    message(FATAL_ERROR "consumer_test.cmake: -D${variable}= is required")
  endif()
endforeach()

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE output ERROR_VARIABLE output)
  if(NOT result EQUAL 0)
    list(JOIN ARGN " " command)
    message(FATAL_ERROR "failed (${result}): ${command}\n${output}")
  endif()
  set(output "${output}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(file include/graspq/grasp/grasped_object.h lib/cmake/graspq/graspqConfig.cmake
             lib/cmake/graspq/graspqConfigVersion.cmake lib/cmake/graspq/graspqTargets.cmake)
  if(NOT EXISTS ${prefix}/${file})
    message(FATAL_ERROR "not installed: ${prefix}/${file}")
  endif()
endforeach()
# Only the install prefix: the consumer must find graspq through the package, not the build tree.
# The compiler launcher (ccache) is passed on when the environment sets one.
run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/packaging/consumer -B ${WORK_DIR}/build -G ${GENERATOR}
    -DCMAKE_BUILD_TYPE=${BUILD_TYPE} -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_FIND_PACKAGE_NO_PACKAGE_REGISTRY=ON)
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/consumer ${SOURCE_DIR}/examples/ellipsoid.off ${SOURCE_DIR}/examples/ellipsoid.grasps.jsonl tripod)
message(STATUS "consumer: ${output}")
# examples/ellipsoid.grasps.jsonl's tripod, as `graspq eval` prints it (README.md).
if(NOT output MATCHES "^tripod: force_closure 1 Q1 0\\.185572 Q_OWS 0\\.236868")
  message(FATAL_ERROR "unexpected consumer output: ${output}")
endif()
if(EXISTS ${prefix}/bin/graspq)  # GRASPQ_BUILD_APPS
  run(${prefix}/bin/graspq --version)
  message(STATUS "installed graspq --version: ${output}")
  if(NOT output MATCHES "^graspq ${VERSION}\n")
    message(FATAL_ERROR "the installed graspq --version does not print ${VERSION}")
  endif()
endif()

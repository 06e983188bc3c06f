# graspq's Python package (docs/python.md): python/graspq, with the extension module
# graspq._graspq (pybind11) built into it, next to the .py files, as an editable install would
# place it (git ignores it). Import it with PYTHONPATH=python, or through the graspq.pth that
# scripts/setup.sh writes; the graspq CLI's --plot options run python/graspq/plots.py this way.
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "GRASPQ_BUILD_PYTHON needs Python >= 3.11 with its development files and pybind11 "
                      "(Debian: python3-dev pybind11-dev)")
endif()

set(GRASPQ_PYTHON_DIR ${CMAKE_CURRENT_SOURCE_DIR})
# Where the extension module is written: python/graspq by default (so that PYTHONPATH=python or
# the graspq.pth of scripts/setup.sh imports it); `pip install .` (setup.py) points it at its own
# build folder instead, leaving the checkout alone.
set(GRASPQ_PYTHON_OUTPUT_DIR ${GRASPQ_PYTHON_DIR}/graspq CACHE PATH "Where graspq._graspq is built")

file(GLOB GRASPQ_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no LTO and no stripping (the cores are shared; the module links the static library).
pybind11_add_module(graspq_python MODULE NO_EXTRAS ${GRASPQ_PYTHON_SOURCES})
graspq_unity_build(graspq_python)
set_target_properties(graspq_python PROPERTIES OUTPUT_NAME _graspq LIBRARY_OUTPUT_DIRECTORY ${GRASPQ_PYTHON_OUTPUT_DIR})
target_link_libraries(graspq_python PRIVATE graspq::graspq TBB::tbb nlohmann_json::nlohmann_json
  $<BUILD_INTERFACE:graspq_build_flags>)
target_compile_definitions(graspq_python PRIVATE GRASPQ_VERSION="${PROJECT_VERSION}")

if(GRASPQ_BUILD_TESTS)
  # pytest: the bindings against the graspq executable on the same grasps, errors, threads, plots.
  add_test(NAME python_tests
    COMMAND ${Python_EXECUTABLE} -m pytest ${CMAKE_CURRENT_SOURCE_DIR}/tests -q -rs -p no:cacheprovider
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python_tests PROPERTIES TIMEOUT 300 ENVIRONMENT
    "PYTHONPATH=${GRASPQ_PYTHON_DIR};MPLBACKEND=Agg;GRASPQ_SOURCE_DIR=${PROJECT_SOURCE_DIR};GRASPQ_CLI=$<$<TARGET_EXISTS:graspq_cli>:$<TARGET_FILE:graspq_cli>>")
endif()

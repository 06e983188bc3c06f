// graspq._graspq: the compiled part of the graspq Python package (python/graspq/__init__.py
// re-exports it). One file per part of the library: mesh_bindings.cpp, wrench_bindings.cpp,
// evaluation_bindings.cpp, analysis_bindings.cpp.
#include "bindings.h"

#ifndef GRASPQ_VERSION
#define GRASPQ_VERSION "unknown"
#endif

namespace graspq::python { void bindView(py::module_& module); }  // view_bindings.cpp

PYBIND11_MODULE(_graspq, module) {
  namespace py = pybind11;
  module.doc() =
      "graspq: exact grasp quality (Ferrari-Canny Q1, object-wrench-space Q_OWS), the C++ library "
      "bound with pybind11. Use the graspq package, which re-exports everything here.";
  module.attr("__version__") = GRASPQ_VERSION;

  // graspq::InputError (a bad file, parameter or grasp) becomes graspq.InputError, a ValueError,
  // with the library's message unchanged (the CLI prints the same text after "graspq: error: ").
  py::register_exception<graspq::InputError>(module, "InputError", PyExc_ValueError)
      .attr("__doc__") =
      "Invalid input (file, parameter, grasp). The message names what was wrong, exactly as the "
      "graspq command line prints it.";

  graspq::python::bindMesh(module);
  graspq::python::bindWrench(module);
  graspq::python::bindEvaluation(module);
  graspq::python::bindAnalysis(module);  // after bindEvaluation: it adds methods to GraspedObject
  graspq::python::bindBatch(module);  // after bindEvaluation: it holds Quality objects
  graspq::python::bindView(module);
}

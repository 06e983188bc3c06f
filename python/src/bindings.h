// The graspq Python module (graspq._graspq): helpers shared by the binding files.
// Arrays come in as numpy arrays (any float dtype, copied to Eigen) and are checked here, so that
// a wrong shape is a graspq.InputError naming the argument instead of pybind11's generic
// "incompatible function arguments". Option names and defaults are those of `graspq eval`.
#pragma once

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "graspq/types.h"
#include "graspq/wrench/friction_cone.h"
#include "graspq/wrench/wrench_space.h"

namespace graspq::python {

namespace py = pybind11;

// Each binding file registers its part of the module.
void bindMesh(py::module_& module);
void bindWrench(py::module_& module);
void bindEvaluation(py::module_& module);
void bindAnalysis(py::module_& module);
void bindBatch(py::module_& module);

/// An N x 3 array (positions, normals, vertices). @throws InputError naming `name` otherwise.
Points3 toPoints3(const py::handle& value, const std::string& name);
/// An N x 6 array of wrenches (a single 6-vector is one row).
WrenchPoints toWrenchPoints(const py::handle& value, const std::string& name);
/// A 3-vector.
Eigen::Vector3d toVector3(const py::handle& value, const std::string& name);
/// Contacts from positions and normals, N x 3 each (the normals are outward; not validated here:
/// GraspedObject::evaluate and parseGrasp validate them with the library's messages).
std::vector<Contact> toContacts(const py::handle& positions, const py::handle& normals);

/// A validated friction model (validateFrictionModel's messages).
FrictionModel makeFrictionModel(double friction, int cone_edges, const std::string& convention);

/// JSON (either flavour) as plain Python objects: dict, list, str, int, float, bool, None.
template <class Json>
py::object toPython(const Json& value) {
  using Type = nlohmann::json::value_t;
  switch (value.type()) {
    case Type::boolean: return py::bool_(value.template get<bool>());
    case Type::number_integer: return py::int_(value.template get<long long>());
    case Type::number_unsigned: return py::int_(value.template get<unsigned long long>());
    case Type::number_float: return py::float_(value.template get<double>());
    case Type::string: return py::str(value.template get<std::string>());
    case Type::array: {
      py::list list;
      for (const auto& element : value) list.append(toPython(element));
      return list;
    }
    case Type::object: {
      py::dict dict;
      for (const auto& item : value.items()) dict[py::str(item.key())] = toPython(item.value());
      return dict;
    }
    default: return py::none();
  }
}

/// A Python object (dict, list, ...) as JSON, through Python's json module (so that its rules on
/// NaN and non-string keys apply, and the library's parsers see exactly what a file would hold).
nlohmann::json toJson(const py::handle& value);

}  // namespace graspq::python

// numpy <-> Eigen conversions with graspq.InputError messages, and the CLI's option spellings.
#include <cstring>

#include "bindings.h"

namespace graspq::python {
namespace {

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string shapeText(const DoubleArray& array) {
  std::string text = "(";
  for (py::ssize_t k = 0; k < array.ndim(); ++k) {
    text += (k ? ", " : "") + std::to_string(array.shape(k));
  }
  return text + (array.ndim() == 1 ? ",)" : ")");
}

DoubleArray asDoubles(const py::handle& value, const std::string& name) {
  DoubleArray array = DoubleArray::ensure(value);
  if (!array) throw InputError(name + " must be an array of numbers");
  return array;
}

/// Copies an array of shape (N, columns) (or (columns,) when `allow_vector`) row by row.
template <int Columns>
Eigen::Matrix<double, Eigen::Dynamic, Columns, Eigen::RowMajor> toRows(const py::handle& value,
                                                                      const std::string& name,
                                                                      bool allow_vector) {
  const DoubleArray array = asDoubles(value, name);
  const bool vector = allow_vector && array.ndim() == 1 && array.shape(0) == Columns;
  if (!vector && (array.ndim() != 2 || array.shape(1) != Columns)) {
    throw InputError(name + " must be an N x " + std::to_string(Columns) + " array, got shape " + shapeText(array));
  }
  Eigen::Matrix<double, Eigen::Dynamic, Columns, Eigen::RowMajor> rows(vector ? 1 : array.shape(0), Columns);
  if (rows.size() > 0) std::memcpy(rows.data(), array.data(), sizeof(double) * static_cast<std::size_t>(rows.size()));
  return rows;
}

}  // namespace

Points3 toPoints3(const py::handle& value, const std::string& name) { return toRows<3>(value, name, false); }

WrenchPoints toWrenchPoints(const py::handle& value, const std::string& name) { return toRows<6>(value, name, true); }

Eigen::Vector3d toVector3(const py::handle& value, const std::string& name) {
  const DoubleArray array = asDoubles(value, name);
  if (array.ndim() != 1 || array.shape(0) != 3) {
    throw InputError(name + " must be a vector of 3 numbers, got shape " + shapeText(array));
  }
  return {array.at(0), array.at(1), array.at(2)};
}

std::vector<Contact> toContacts(const py::handle& positions, const py::handle& normals) {
  const Points3 p = toPoints3(positions, "positions");
  const Points3 n = toPoints3(normals, "normals");
  if (p.rows() != n.rows()) {
    throw InputError("positions and normals must have the same number of rows, got " + std::to_string(p.rows()) +
                     " and " + std::to_string(n.rows()));
  }
  std::vector<Contact> contacts(static_cast<std::size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) {
    contacts[static_cast<std::size_t>(i)] = Contact{p.row(i).transpose(), n.row(i).transpose()};
  }
  return contacts;
}

FrictionModel makeFrictionModel(double friction, int cone_edges, const std::string& convention) {
  FrictionModel model{friction, cone_edges, parseConeConvention(convention)};
  validateFrictionModel(model);
  return model;
}

nlohmann::json toJson(const py::handle& value) {
  const std::string text = py::module_::import("json").attr("dumps")(value).cast<std::string>();
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace graspq::python

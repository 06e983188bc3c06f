/// @file
/// @brief Which disturbance wrenches make up the object wrench space (docs/ows-model.md).
#pragma once

#include <span>
#include <string_view>

#include "graspq/names.h"

namespace graspq {

/// Where the OWS puts its points and which normal their friction cones take.
enum class OwsModel {
  /// At every mesh vertex with a usable normal, the d cone edges of the area-weighted vertex
  /// normal (Liu and Carpin's sampling; docs/design.md section 1). m*d points for m vertices. Its
  /// hull changes when a flat face is subdivided (new vertices, and corner normals move).
  kVertex,
  /// At each corner of every triangle of non-zero area, the d cone edges of that triangle's own
  /// outward unit normal (3 x triangles x d points before identical (corner, normal) groups are
  /// merged). Its hull is the hull of every unit disturbance force on the surface, so subdividing
  /// a flat face leaves it unchanged.
  kFace,
};

/// "vertex", "face": the name of each model, as front ends and records spell it.
std::span<const NamedValue<OwsModel>> owsModelNames();

/// "vertex" or "face".
std::string_view toString(OwsModel model);
/// The model named `name`. @throws InputError naming the known models.
OwsModel parseOwsModel(std::string_view name);

}  // namespace graspq

// Meshes: TriangleMesh (graspq.Mesh), loadMesh (graspq.load_mesh) and the docs/design.md section 1
// properties (graspq.MeshProperties).
#include "bindings.h"
#include "graspq/mesh/load_mesh.h"
#include "graspq/mesh/mass_properties.h"

namespace graspq::python {
namespace {

/// A mesh from arrays, built like a file's: identical vertices joined exactly, unused vertices
/// dropped (so the same triangles give the same mesh, and the same metrics, as from a file).
TriangleMesh meshFromArrays(const py::handle& vertices, const py::handle& triangles) {
  const Points3 v = toPoints3(vertices, "vertices");
  const auto t = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(triangles);
  if (!t || t.ndim() != 2 || t.shape(1) != 3) throw InputError("triangles must be an M x 3 array of vertex indices");
  TriangleMesh raw;
  raw.vertices = v;
  raw.triangles.resize(t.shape(0), 3);
  for (py::ssize_t i = 0; i < t.shape(0); ++i) {
    for (py::ssize_t k = 0; k < 3; ++k) {
      const long long index = t.at(i, k);
      if (index < 0 || index >= v.rows()) {
        throw InputError("mesh: triangle " + std::to_string(i) + " has vertex index " + std::to_string(index) +
                         " out of range [0, " + std::to_string(v.rows()) + ")");
      }
      raw.triangles(i, k) = static_cast<int>(index);
    }
  }
  validateMesh(raw, "mesh");
  MeshBuilder builder;
  std::vector<int> joined(static_cast<std::size_t>(v.rows()));
  for (Eigen::Index i = 0; i < v.rows(); ++i) joined[static_cast<std::size_t>(i)] = builder.addVertex(v(i, 0), v(i, 1), v(i, 2));
  for (Eigen::Index i = 0; i < raw.triangles.rows(); ++i) {
    const int corners[3] = {joined[static_cast<std::size_t>(raw.triangles(i, 0))],
                            joined[static_cast<std::size_t>(raw.triangles(i, 1))],
                            joined[static_cast<std::size_t>(raw.triangles(i, 2))]};
    builder.addPolygon(corners);
  }
  TriangleMesh mesh = builder.build();
  validateMesh(mesh, "mesh");
  return mesh;
}

}  // namespace

void bindMesh(py::module_& m) {
  py::class_<TriangleMesh>(m, "Mesh",
                           "An indexed triangle mesh: vertices (V x 3, float64) and triangles (T x 3, int32).")
      .def(py::init(&meshFromArrays), py::arg("vertices"), py::arg("triangles"),
           "Mesh(vertices, triangles): from a V x 3 array of coordinates and a T x 3 array of vertex "
           "indices. As for a file, vertices with identical coordinates are joined exactly and unused "
           "vertices are dropped, so indices may be renumbered (read them back from .vertices and "
           ".triangles). Raises InputError for a bad index, a non-finite coordinate or no area.")
      .def_property_readonly(
          "vertices", [](const TriangleMesh& mesh) -> const Points3& { return mesh.vertices; },
          py::return_value_policy::reference_internal, "V x 3 vertex coordinates (read-only view)")
      .def_property_readonly(
          "triangles", [](const TriangleMesh& mesh) -> const Triangles& { return mesh.triangles; },
          py::return_value_policy::reference_internal, "T x 3 vertex indices, as stored (read-only view)")
      .def("__repr__", [](const TriangleMesh& mesh) {
        return "Mesh(" + std::to_string(mesh.vertices.rows()) + " vertices, " + std::to_string(mesh.triangles.rows()) +
               " triangles)";
      });

  py::class_<LoadedMesh>(m, "LoadedMesh", "A mesh as read from a file, with what the reader noticed.")
      .def_readonly("mesh", &LoadedMesh::mesh, "the Mesh")
      .def_readonly("format", &LoadedMesh::format,
                    "'off', 'stl-ascii', 'stl-binary', 'obj', 'ply-ascii', 'ply-binary' or 'assimp:<ext>'")
      .def_readonly("warnings", &LoadedMesh::warnings, "the reader's warnings, one line each, naming the file");

  m.def(
      "load_mesh",
      [](const std::filesystem::path& path, bool lenient_stl) {
        try {
          return loadMesh(path, MeshLoadOptions{.strict_stl = !lenient_stl});
        } catch (const StrictStlError& e) {
          throw InputError(std::string(e.what()) + "; pass lenient_stl=True to read it anyway");
        }
      },
      py::arg("path"), py::arg("lenient_stl") = false,
      "load_mesh(path, lenient_stl=False) -> LoadedMesh\n\n"
      "Reads OFF and STL (graspq's double-precision readers) or any format assimp knows (OBJ, PLY, "
      "...; single precision). lenient_stl reads STL files that break the format's soft rules, with "
      "warnings (the CLI's --lenient-stl). Raises InputError naming the file and the problem.");

  py::class_<MeshProperties>(m, "MeshProperties",
                             "What docs/design.md section 1 derives from a mesh: orientation, closedness, centre of "
                             "mass, vertex normals, rho.")
      .def_readonly("oriented_triangles", &MeshProperties::oriented_triangles,
                    "triangles with outward winding (flipped when the signed volume was negative)")
      .def_readonly("orientation_flipped", &MeshProperties::orientation_flipped, "True when the triangles were reoriented to face outwards")
      .def_readonly("closed", &MeshProperties::closed, "every edge is shared by exactly two triangles")
      .def_readonly("boundary_edges", &MeshProperties::boundary_edges, "edges used by one triangle only (0 for a closed mesh)")
      .def_readonly("nonmanifold_edges", &MeshProperties::nonmanifold_edges, "edges used by more than two triangles")
      .def_readonly("degenerate_triangles", &MeshProperties::degenerate_triangles, "triangles of zero area (left out)")
      .def_readonly("area", &MeshProperties::area, "surface area (mesh units squared)")
      .def_readonly("area_centroid", &MeshProperties::area_centroid, "(3,) area-weighted centroid of the surface (mesh units)")
      .def_readonly("volume", &MeshProperties::volume, "meaningful for closed meshes only")
      .def_readonly("center_of_mass", &MeshProperties::center_of_mass,
                    "the volume centroid of a closed mesh; the area centroid of an open one")
      .def_readonly("center_is_area_centroid", &MeshProperties::center_is_area_centroid, "True when center_of_mass is the area centroid (an open mesh or a mesh without volume)")
      .def_readonly("rho", &MeshProperties::rho, "max distance from the centre of mass to a vertex (torque scale of Q1)")
      .def_readonly("vertex_normals", &MeshProperties::vertex_normals,
                    "V x 3 area-weighted outward vertex normals (zero rows for skipped vertices)")
      .def_readonly("normal_vertices", &MeshProperties::normal_vertices,
                    "indices of the vertices with a usable normal: the OWS sample points")
      .def("__repr__", [](const MeshProperties& p) {
        return std::string("MeshProperties(closed=") + (p.closed ? "True" : "False") + ", area=" + std::to_string(p.area) +
               ", volume=" + std::to_string(p.volume) + ", rho=" + std::to_string(p.rho) + ")";
      });

  m.def("mesh_properties", &computeMeshProperties, py::arg("mesh"),
        "mesh_properties(mesh) -> MeshProperties (docs/design.md section 1).");
}

}  // namespace graspq::python

// graspq._graspq._view_page: the page of `graspq view` (web/cpp/view_page.h), for graspq.view()
// (python/graspq/viewer.py, which turns Grasp, Quality and dict arguments into JSON lines).
#include "bindings.h"
#include "evaluation.h"
#include "view_page.h"

namespace graspq::python {

void bindView(py::module_& m) {
  m.def(
      "_view_page",
      [](const PyGraspedObject& object, const std::vector<std::string>& grasp_lines, const std::string& grasp_file,
         const std::vector<std::string>& result_lines, const std::string& results_name, const std::string& surface,
         const std::string& title, double friction, int cone_edges, const std::optional<std::string>& contact_model,
         std::optional<double> torsional_friction) {
        view::requireViewer();
        FrictionModel model;  // checked as Grasp() and `graspq view` check theirs
        model.friction = friction;
        model.cone_edges = cone_edges;
        std::optional<ContactModel> named;
        if (contact_model) named = parseContactModel(*contact_model);
        model.contact = named.value_or(ContactModel::kHard);
        model.torsional_friction = torsional_friction;
        validateFrictionModel(model);
        view::ViewInput input;
        input.object = &object.object();
        input.mesh_name = std::filesystem::path(object.source()).filename().string();
        input.title = title.empty() ? input.mesh_name : title;
        input.warnings = object.warnings();
        if (!grasp_file.empty()) {
          input.grasps = view::readViewGrasps(grasp_file, object.object(), friction, cone_edges, input.warnings);
        }
        for (std::size_t k = 0; k < grasp_lines.size(); ++k) {
          const std::string where = "grasp " + std::to_string(k);
          const nlohmann::json json = nlohmann::json::parse(grasp_lines[k], nullptr, /*allow_exceptions=*/false);
          if (json.is_discarded()) throw InputError(where + ": not JSON");
          input.grasps.push_back(view::makeViewGrasp(parseGrasp(json, where, "grasp " + std::to_string(k)),
                                                     object.object(), friction, cone_edges));
        }
        // The page shows each grasp's, gamma as evaluate() resolves it (the object's default when None).
        view::applyContactModel(input.grasps, named, torsionalFriction(model, object.object().properties().rho));
        if (!results_name.empty()) {
          std::vector<nlohmann::json> results;
          for (std::size_t k = 0; k < result_lines.size(); ++k) {
            nlohmann::json json = nlohmann::json::parse(result_lines[k], nullptr, /*allow_exceptions=*/false);
            if (json.is_discarded() || !json.is_object() || !json.contains("id") || !json["id"].is_string()) {
              throw InputError("result " + std::to_string(k) + ": not a result record with a string \"id\"");
            }
            results.push_back(std::move(json));
          }
          view::matchResults(input.grasps, results, input.warnings);
          input.results_name = results_name;
        }
        if (!surface.empty()) input.surface = view::readSurfacePly(surface);
        std::string page = view::viewPage(input);
        return py::make_tuple(py::bytes(page), input.warnings);
      },
      py::arg("object"), py::arg("grasp_lines"), py::arg("grasp_file") = "", py::arg("result_lines") = std::vector<std::string>{},
      py::arg("results_name") = "", py::arg("surface") = "", py::arg("title") = "", py::arg("friction") = 0.5,
      py::arg("cone_edges") = 8, py::arg("contact_model") = py::none(),
      py::arg("torsional_friction") = py::none(),
      "The HTML page of graspq view and its warnings (use graspq.view). grasp_lines: grasps as JSON; grasp_file: a "
      "grasp file read as graspq view reads it; result_lines: graspq eval records as JSON, matched by id.");
  m.def("_viewer_available", &view::viewerAvailable, "Whether graspq was built with the viewer's page script.");
  m.def("_three_version", &view::threeVersion, "three.js's version in the viewer's page script.");
}

}  // namespace graspq::python

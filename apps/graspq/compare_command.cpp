#include "compare_command.h"

#include <CLI/CLI.hpp>
#include <cmath>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "cli_common.h"
#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/surface_analysis.h"
#include "graspq/mesh/surface_sampling.h"
#include "graspq/metrics/disturbance_surface.h"
#include "graspq/metrics/ranking.h"

namespace graspq::cli {
namespace {

/// One grasp to compare, with its evaluation.
struct Candidate {
  GraspSpec grasp;
  FrictionModel model;
  GraspQuality quality;
  std::string error;  // set when evaluation threw (invalid contact)
  std::vector<std::string> warnings;
};

std::string directionText(const Eigen::Vector3d& v) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, "(%.3f, %.3f, %.3f)", v.x(), v.y(), v.z());
  return buffer;
}

/// The Fig. 6 summary of a grasp: values, ranks, and the disturbance that limits it, computed
/// from its full GWS (qhull) by DisturbanceResistance.
struct Limit {
  bool valid = false;
  std::string message;
  LimitingDisturbance disturbance;
};

}  // namespace

CLI::App* addCompareCommand(CLI::App& app, CompareArguments& a) {
  CLI::App* command =
      addMeshCommand(app, "compare",
                     "Q1 against Q_OWS over a set of grasps: Kendall tau-b and the most discordant pairs with the "
                     "disturbance that limits each grasp (Fig. 6 of Liu and Carpin's OWS paper, CASE 2015)",
                     a.mesh);
  CLI::Option* grasps = command->add_option(
      "--grasps,-g", a.grasps, "grasp file: JSON Lines, or a JSON array of grasps; - reads standard input");
  CLI::Option* sample = command->add_option("--sample", a.sample,
                                            "compare this many sampled grasps instead (uniform by area, face normals)");
  grasps->excludes(sample);
  command->add_option("--contacts", a.contacts, "contacts per sampled grasp")->default_val(4);
  command->add_option("--seed", a.seed, "random seed of the sampler")->default_val(1);
  command->add_option("--friction,--mu", a.friction, "friction coefficient mu > 0 (a grasp's \"friction\" overrides)")
      ->default_val(0.5);
  command
      ->add_option("--cone-edges,-d", a.cone_edges, "friction cone edges d >= 3 (a grasp's \"cone_edges\" overrides)")
      ->default_val(8);
  addOwsModelOption(command, a.ows_model);
  addGwsOption(command, a.gws);
  addContactModelOptions(command, a.contact_model, a.torsional_friction);
  addContactCheckOptions(command, a.contact_check);
  command->add_option("--top-pairs", a.top_pairs, "how many of the most discordant pairs to report")->default_val(5);
  command->add_option("--format", a.format, "json (machine-readable) or table (for people)")
      ->check(CLI::IsMember({"json", "table"}))
      ->default_val("json");
  return command;
}

int runCompare(const CompareArguments& arguments) {
  if (arguments.grasps.empty() == (arguments.sample <= 0)) {
    throw InputError("compare needs either --grasps FILE or --sample N (N > 0)");
  }
  if (arguments.sample > 0 && arguments.contacts < 1) {
    throw InputError("--contacts must be at least 1, got " + std::to_string(arguments.contacts));
  }
  EvaluationOptions options;  // Q1 and Q_OWS by the support method
  options.metrics = {.q1 = true, .qows = true, .qellipsoid = false, .qtws = false};
  options.friction.friction = arguments.friction;
  options.friction.cone_edges = arguments.cone_edges;
  if (!arguments.contact_model.empty()) {  // a named model applies to jaw grasps too, as in eval
    options.friction.contact = parseContactModel(arguments.contact_model);
    options.jaw_contact_model = options.friction.contact;
  }
  options.friction.torsional_friction = arguments.torsional_friction;
  options.ows_model = parseOwsModel(arguments.ows_model);
  options.gws = parseGwsNorm(arguments.gws);
  validateFrictionModel(options.friction);
  ContactCheckOptions check = arguments.contact_check.options();
  check.enabled = !arguments.grasps.empty();  // sampled contacts are on the surface by construction
  validateContactCheckOptions(check);
  std::vector<GraspLine> lines;
  if (!arguments.grasps.empty()) lines = readGraspFile(arguments.grasps);  // before the mesh: fail fast
  const auto owned = loadObject(arguments.mesh);
  const GraspedObject& object = *owned;
  options.friction = withTorsionalFriction(options.friction, object.properties().rho);  // as eval's records

  std::vector<GraspSpec> specs;
  std::size_t malformed = 0;
  if (!arguments.grasps.empty()) {
    for (const GraspLine& line : lines) {
      if (!line.grasp) {
        warn(line.error);
        ++malformed;
        continue;
      }
      specs.push_back(*line.grasp);
    }
  } else {
    const SurfaceSampler sampler(object.mesh(), object.properties());
    for (int i = 0; i < arguments.sample; ++i) {
      GraspSpec grasp;
      grasp.id = "s" + std::to_string(i);
      grasp.contacts = sampleUniformGrasp(sampler, arguments.contacts, arguments.seed, static_cast<std::size_t>(i));
      specs.push_back(std::move(grasp));
    }
  }
  // In parallel; the object's OWS index is built once, before, and shared. A contact without a
  // normal moves to the closest surface point; the grasps reported carry the snapped contacts.
  std::vector<Candidate> candidates;
  for (GraspEvaluation& e : evaluateGrasps(object, specs, options, 0, check)) {
    Candidate c;
    c.grasp = specs[candidates.size()];
    c.grasp.contacts = std::move(e.contacts);
    c.grasp.contacts_without_normal.clear();
    c.model = e.model;
    c.quality = e.quality;
    c.error = e.error;
    c.warnings = std::move(e.warnings);
    candidates.push_back(std::move(c));
  }

  const std::size_t total = arguments.grasps.empty() ? candidates.size() : lines.size();
  std::vector<std::size_t> closure;  // indices of the force-closure grasps
  std::size_t not_closure = 0, failed = 0;
  GraspWarnings warnings;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const Candidate& c = candidates[i];
    warnings.add(c.warnings);
    if (!c.error.empty()) {
      warn(c.error);
      ++malformed;
    } else if (c.quality.status == QualityStatus::kOk) {
      closure.push_back(i);
    } else if (c.quality.status == QualityStatus::kNotForceClosure) {
      ++not_closure;
    } else {
      ++failed;
    }
  }
  std::vector<double> q1, qows;
  for (std::size_t i : closure) {
    q1.push_back(candidates[i].quality.q1);
    qows.push_back(candidates[i].quality.qows);
  }
  const KendallTau tau = kendallTau(q1, qows);
  const std::vector<std::size_t> rank_q1 = descendingRanks(q1), rank_qows = descendingRanks(qows);
  const std::vector<DiscordantPair> pairs = mostDiscordantPairs(q1, qows, arguments.top_pairs);
  warnings.finish("each grasp of a reported pair has its own \"warnings\"");
  if (closure.size() < 2) warn("fewer than 2 force-closure grasps: Kendall tau is undefined");

  // The limiting disturbance of every grasp in a reported pair, from its full GWS.
  std::map<std::size_t, Limit> limits;  // by position in `closure`
  for (const DiscordantPair& pair : pairs) {
    for (std::size_t k : {pair.preferred_by_x, pair.preferred_by_y}) {
      if (limits.count(k)) continue;
      const Candidate& c = candidates[closure[k]];
      const DisturbanceResistance resistance(object.disturbanceCones(c.model, {}), c.grasp.contacts, options.gws);
      Limit limit;
      if (resistance.forceClosure()) {
        limit.valid = true;
        limit.disturbance = resistance.limiting();
        // The disturbance cones are the vertex model's: with the face model, Q_OWS differs by design.
        const double difference = std::abs(limit.disturbance.qows - c.quality.qows) / c.quality.qows;
        if (options.ows_model == OwsModel::kVertex && difference > 1e-9) {
          warn("grasp " + c.grasp.id + ": Q_OWS from the full hull (" + formatValue(limit.disturbance.qows) +
               ") and from the support method (" + formatValue(c.quality.qows) + ") differ by " +
               formatValue(difference) + " relative");
        }
      } else {
        limit.message = std::string(toString(resistance.status())) + ": " + resistance.message();
      }
      limits[k] = limit;
    }
  }

  auto graspJson = [&](std::size_t k) {
    const Candidate& c = candidates[closure[k]];
    nlohmann::ordered_json g;
    g["id"] = c.grasp.id;
    g["q1"] = c.quality.q1;
    g["qows"] = c.quality.qows;
    g["rank_q1"] = rank_q1[k];
    g["rank_qows"] = rank_qows[k];
    const Limit& limit = limits.at(k);
    if (limit.valid) {
      const LimitingDisturbance& d = limit.disturbance;
      // Fig. 6: every unit disturbance force (any vertex, any cone edge) is resisted up to
      // intensity Q_OWS; this one reaches the GWS boundary at exactly that intensity.
      g["largest_disturbance"] = d.qows;
      nlohmann::ordered_json limiting = limitingDisturbanceJson(d);
      limiting.erase("intensity");  // it is largest_disturbance
      g["limiting_disturbance"] = std::move(limiting);
    } else {
      g["largest_disturbance"] = nullptr;
      g["limiting_disturbance"] = nullptr;
      g["message"] = limit.message;
    }
    g["grasp"] = graspToJson(c.grasp);
    if (!c.warnings.empty()) g["warnings"] = c.warnings;
    return g;
  };

  if (arguments.format == "table") {
    std::cout << "graspq compare: " << arguments.mesh.mesh << (options.gws == GwsNorm::kLinf ? " (GWS linf)" : "")
              << ": " << total << " grasps, " << closure.size()
              << " force closure, " << not_closure << " not force closure"
              << (failed ? ", " + std::to_string(failed) + " numerical failures" : "")
              << (malformed ? ", " + std::to_string(malformed) + " malformed" : "") << "\n";
    std::cout << "Kendall tau-b (Q1 vs Q_OWS): "
              << (std::isnan(tau.tau_b) ? std::string("undefined") : formatValue(tau.tau_b)) << " over " << tau.pairs
              << " pairs (" << tau.concordant << " concordant, " << tau.discordant << " discordant, "
              << tau.pairs - tau.concordant - tau.discordant << " tied)\n";
    if (pairs.empty()) {
      std::cout << "no discordant pair: the two metrics rank these grasps alike\n";
    } else {
      std::cout << "\nmost discordant pairs (discordance = sqrt(ln(q1 ratio) * ln(qows ratio))):\n";
      std::vector<std::vector<std::string>> rows = {{"pair", "discordance", "prefers", "grasp", "q1", "rank", "qows",
                                                     "rank", "limiting vertex", "limiting force"}};
      for (std::size_t p = 0; p < pairs.size(); ++p) {
        for (int side = 0; side < 2; ++side) {
          const std::size_t k = side == 0 ? pairs[p].preferred_by_x : pairs[p].preferred_by_y;
          const Candidate& c = candidates[closure[k]];
          const Limit& limit = limits.at(k);
          rows.push_back({side == 0 ? std::to_string(p + 1) : "", side == 0 ? formatValue(pairs[p].discordance) : "",
                          side == 0 ? "q1" : "qows", c.grasp.id, formatValue(c.quality.q1), std::to_string(rank_q1[k]),
                          formatValue(c.quality.qows), std::to_string(rank_qows[k]),
                          limit.valid ? std::to_string(limit.disturbance.mesh_vertex) : "-",
                          limit.valid
                              ? formatValue(limit.disturbance.qows) + " x " + directionText(limit.disturbance.direction)
                              : "-"});
        }
      }
      printTable(rows);
    }
  } else {
    nlohmann::ordered_json out;
    out["mesh"] = arguments.mesh.mesh;
    if (arguments.grasps.empty()) {
      out["sample"] = {{"grasps", arguments.sample}, {"contacts", arguments.contacts}, {"seed", arguments.seed}};
    } else {
      out["grasps_file"] = arguments.grasps;
    }
    out["method"] = std::string(toString(options.method));
    out["ows_model"] = std::string(toString(options.ows_model));
    out["gws"] = std::string(toString(options.gws));
    out["contact_model"] = std::string(toString(options.friction.contact));
    if (options.friction.contact == ContactModel::kSoft) out["torsional_friction"] = *options.friction.torsional_friction;
    out["grasps"] = total;
    out["force_closure"] = closure.size();
    out["not_force_closure"] = not_closure;
    out["numerical_failures"] = failed;
    out["malformed"] = malformed;
    out["kendall_tau_b"] = std::isnan(tau.tau_b) ? nlohmann::json(nullptr) : nlohmann::json(tau.tau_b);
    out["pairs"] = tau.pairs;
    out["concordant"] = tau.concordant;
    out["discordant"] = tau.discordant;
    out["ties_q1"] = tau.ties_x;
    out["ties_qows"] = tau.ties_y;
    out["ties_both"] = tau.ties_both;
    out["discordance"] = "sqrt(ln(q1_a / q1_b) * ln(qows_b / qows_a)) for grasp a preferred by Q1, b by Q_OWS";
    nlohmann::ordered_json top = nlohmann::ordered_json::array();
    for (const DiscordantPair& pair : pairs) {
      top.push_back({{"discordance", pair.discordance},
                     {"log_ratio_q1", pair.log_ratio_x},
                     {"log_ratio_qows", pair.log_ratio_y},
                     {"preferred_by_q1", graspJson(pair.preferred_by_x)},
                     {"preferred_by_qows", graspJson(pair.preferred_by_y)}});
    }
    out["top_pairs"] = top;
    std::cout << out.dump(2) << "\n";
  }
  return malformed > 0 ? 2 : 0;
}

}  // namespace graspq::cli

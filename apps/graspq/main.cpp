// graspq: grasp quality from the command line. Thin over the library: parse, dispatch, report.
#include <CLI/CLI.hpp>
#include <iostream>

#include "bench_command.h"
#include "cli_common.h"
#include "commands.h"
#include "compare_command.h"
#include "plan_command.h"
#include "surface_command.h"
#include "view_command.h"
#include "graspq/types.h"

int main(int argc, char** argv) {
  using namespace graspq::cli;
  CLI::App app{"graspq: exact grasp quality (Ferrari-Canny Q1, object-wrench-space Q_OWS)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "graspq " GRASPQ_VERSION);


  InfoArguments info;
  CLI::App* info_command =
      addMeshCommand(app, "info", "print a mesh's properties as JSON (closed, volume, centre of mass, rho)", info.mesh);
  info_command->add_option("--cone-edges", info.cone_edges, "cone edges d, for the OWS point count")->default_val(8);

  EvalArguments eval;
  CLI::App* eval_command =
      addMeshCommand(app, "eval", "evaluate the grasps of a JSON Lines file; JSON Lines out", eval.mesh);
  eval_command->add_option("--grasps,-g", eval.grasps,
                           "grasp file: JSON Lines (one grasp a line) or a JSON array of grasps; - reads standard input")
      ->required();
  eval_command->add_option("--metric", eval.metrics,
                           "comma-separated metrics: q1, qows, qellipsoid, qtws, msv, isotropy, resistance, volume "
                           "(default: q1 and qows, or qellipsoid for the ellipsoid methods; qtws is added when --tws "
                           "is given; resistance needs --wrench or --gravity with --mass)");
  eval_command->add_option("--method", eval.method,
                           "support (exact, fastest), pqh (Q1), paper (Q_OWS, Algorithm 1), brute (full qhull), "
                           "ellipsoid-qhull, ellipsoid-partial (approximate, Borst et al.)")
      ->default_val("support");
  eval_command->add_option("--ows-vertices", eval.ows_vertices,
                           "paper: associate all OWS points (exact) or hull = V(CH(OWS)) by qhull, as in the paper")
      ->check(CLI::IsMember({"all", "hull"}))
      ->default_val("all");
  addOwsModelOption(eval_command, eval.ows_model);
  addGwsOption(eval_command, eval.gws);
  addContactCheckOptions(eval_command, eval.contact_check);
  eval_command->add_option("--memory-budget", eval.memory_budget_mib, "MiB allowed for the OWS points (a grasp past it: limit_exceeded) and for CH(OWS) with --ows-vertices hull")
      ->default_val(8192);
  eval_command->add_option("--tws", eval.tws,
                           "task wrench space: a file of wrenches, one 'fx fy fz tx ty tz' a line (metric qtws)");
  eval_command->add_option("--friction,--mu", eval.friction, "friction coefficient mu > 0 (a grasp's \"friction\" overrides)")
      ->default_val(0.5);
  eval_command->add_option("--cone-edges,-d", eval.cone_edges, "friction cone edges d >= 3 (a grasp's \"cone_edges\" overrides)")
      ->default_val(8);
  eval_command->add_option("--torque-scale", eval.torque_scale, "divide torques by this length for Q1 (default: rho)");
  eval_command->add_option("--cone-convention", eval.cone_convention,
                           "unit-edges (unit forces, the paper) or unit-normal (GraspIt!/Dex-Net)")
      ->check(CLI::IsMember({"unit-edges", "unit-normal"}))
      ->default_val("unit-edges");
  addContactModelOptions(eval_command, eval.contact_model, eval.torsional_friction);
  CLI::Option* wrench = eval_command->add_option("--wrench", eval.wrench,
                           "metric resistance: the wrench to resist, fx,fy,fz,tx,ty,tz (torque about the centre of mass)")
      ->delimiter(',')
      ->expected(6);
  CLI::Option* gravity = eval_command->add_option("--gravity", eval.gravity,
                           "metric resistance: the object's weight m g at its centre of mass, with --mass: gx,gy,gz")
      ->delimiter(',')
      ->expected(3)
      ->excludes(wrench);
  eval_command->add_option("--mass", eval.mass, "the object's mass m > 0 (with --gravity)")->needs(gravity);
  gravity->needs("--mass");
  eval_command->add_option("--format", eval.format, "jsonl (machine-readable) or table (for people)")
      ->check(CLI::IsMember({"jsonl", "table"}))
      ->default_val("jsonl");
  eval_command->add_option("--threads,-j", eval.threads,
                           "grasps evaluated in parallel (the records and their order do not depend on it)")
      ->default_val(1);
  eval_command->add_option("--max-points", eval.max_points,
                           "per grasp: most GWS points (contacts x cone edges); beyond: status limit_exceeded")
      ->default_val(eval.max_points);
  eval_command->add_option("--max-facets", eval.max_facets,
                           "per grasp: most hull facets a method may create; beyond: status limit_exceeded")
      ->default_val(eval.max_facets);
  eval_command->add_option("--time-limit-ms", eval.time_limit_ms,
                           "per grasp: stop a method after this many ms, status time_limit (0: no limit)")
      ->default_val(0);
  eval_command->add_option("--progress-interval", eval.progress_interval_s,
                           "seconds between progress lines on stderr (0: none)")
      ->default_val(eval.progress_interval_s);

  BenchArguments bench;
  CLI::App* bench_command = addMeshCommand(app, "bench",
                                           "time every method side by side on sampled force-closure grasps (Fig. 5 of "
                                           "Liu and Carpin's OWS paper, CASE 2015)",
                                           bench.mesh);
  bench_command->add_option("--grasps", bench.grasps, "force-closure grasps to sample and time")->default_val(100);
  bench_command->add_option("--contacts", bench.contacts, "contacts per grasp")->default_val(4);
  bench_command->add_option("--friction,--mu", bench.friction, "friction coefficient mu > 0")->default_val(0.5);
  bench_command->add_option("--cone-edges,-d", bench.cone_edges, "friction cone edges d >= 3")->default_val(8);
  addContactModelOptions(bench_command, bench.contact_model, bench.torsional_friction, /*per_grasp=*/false,
                         /*several=*/true);
  bench_command->add_option("--methods", bench.methods,
                            "comma-separated: brute, paper, support (Q_OWS); ellipsoid-qhull, ellipsoid-partial "
                            "(Borst et al.); qhull-q1, pqh, support-q1 (Q1); msv, resistance (to a unit weight), "
                            "volume")
      ->default_val(bench.methods);
  bench_command
      ->add_option("--ows-model", bench.ows_models,
                   "OWS models of the OWS methods, comma-separated: vertex, face or vertex,face (each OWS method is "
                   "timed once per model, the face rows named method/face; docs/ows-model.md)")
      ->default_val("vertex");
  addGwsOption(bench_command, bench.gws);
  bench_command->add_option("--max-facets", bench.max_facets,
                            "hull facets a method may create per grasp (as eval; qhull's full hull of the L-infinity GWS "
                            "of 4 contacts at d = 8 has about 460,000)")
      ->default_val(200000);
  bench_command->add_option("--seed", bench.seed, "random seed of the grasp sampler")->default_val(1);
  bench_command->add_option("--threads", bench.threads, "grasps timed in parallel")->default_val(1);
  bench_command->add_option("--csv", bench.csv, "write one row per grasp and method");
  bench_command->add_option("--plot", bench.plot, "write the Fig. 5 plot (PNG, by python3 -m graspq.plots)");
  bench_command->add_option("--json", bench.json, "write the summary as JSON");
  bench_command->add_flag("!--no-setup", bench.setup, "skip the object set-up comparison with CH(OWS) by qhull");
  bench_command->add_option("--setup-timeout", bench.setup_timeout_s, "seconds allowed for CH(OWS) by qhull")->default_val(60);
  bench_command->add_option("--setup-memory", bench.setup_memory_mib, "MiB allowed for CH(OWS) by qhull")->default_val(8192);
  bench_command->add_option("--max-candidates", bench.max_candidates,
                            "stop sampling after this many candidates (default 1000 per grasp)");

  PlanArguments plan;
  CLI::App* plan_command = addPlanCommand(app, plan);
  SurfaceArguments surface;
  CLI::App* surface_command = addSurfaceCommand(app, surface);
  CompareArguments compare;
  CLI::App* compare_command = addCompareCommand(app, compare);
  ViewArguments view;
  CLI::App* view_command = addViewCommand(app, view);

  CLI11_PARSE(app, argc, argv);
  try {
    if (info_command->parsed()) return runInfo(info);
    if (eval_command->parsed()) return runEval(eval);
    if (plan_command->parsed()) return runPlan(plan);
    if (bench_command->parsed()) return runBench(bench);
    if (surface_command->parsed()) return runSurface(surface);
    if (compare_command->parsed()) return runCompare(compare);
    if (view_command->parsed()) return runView(view);
  } catch (const graspq::InputError& error) {
    std::cerr << "graspq: error: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "graspq: internal error: " << error.what() << "\n";
    return 3;
  }
  return 0;
}

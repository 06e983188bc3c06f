// graspq: grasp quality from the command line. Thin over the library: parse, dispatch, report.
#include <CLI/CLI.hpp>
#include <iostream>

#include "bench_command.h"
#include "cli_common.h"
#include "commands.h"
#include "compare_command.h"
#include "plan_command.h"
#include "robust_command.h"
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
  addEvalOptions(eval_command, eval);

  BenchArguments bench;
  CLI::App* bench_command = addMeshCommand(app, "bench",
                                           "time every method side by side on force-closure grasps, sampled or from a "
                                           "grasp file (Fig. 5 of Liu and Carpin's OWS paper, CASE 2015)",
                                           bench.mesh);
  CLI::Option* bench_grasps =
      bench_command->add_option("--grasps", bench.grasps, "force-closure grasps to sample and time")->default_val(100);
  CLI::Option* bench_contacts =
      bench_command->add_option("--contacts", bench.contacts, "contacts per grasp")->default_val(4);
  bench_command
      ->add_option("--grasp-file,-g", bench.grasp_file,
                   "time the methods on the force-closure grasps of this grasp file (as eval reads: JSON Lines or "
                   "a JSON array, contacts or jaws; - reads standard input) instead of sampled ones; a grasp's "
                   "\"friction\", \"cone_edges\", \"contact_model\" and \"torsional_friction\" override, as in eval")
      ->excludes(bench_grasps)
      ->excludes(bench_contacts);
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
  bench_command->add_option("--seed", bench.seed, "random seed of the grasp sampler")
      ->default_val(1)
      ->excludes("--grasp-file");
  bench_command->add_option("--threads", bench.threads, "grasps timed in parallel")->default_val(1);
  bench_command
      ->add_option("--repeat", bench.repeat,
                   "time each method this many times on each grasp and keep the fastest run (grasp order: the "
                   "repeats interleaved like the methods; method order: that many passes): a preempted run "
                   "does not count")
      ->default_val(1);
  bench_command
      ->add_option("--order", bench.order,
                   "grasp: the methods interleaved grasp by grasp (machine drift hits them alike); method: each "
                   "method over all the grasps in a row, as a planner calling one method (warm code and branch "
                   "predictors)")
      ->check(CLI::IsMember({"grasp", "method"}))
      ->default_val("grasp");
  bench_command->add_option("--csv", bench.csv, "write one row per grasp and method");
  bench_command->add_option("--plot", bench.plot, "write the Fig. 5 plot (PNG, by python3 -m graspq.plots)");
  bench_command->add_option("--json", bench.json, "write the summary as JSON");
  bench_command->add_flag("!--no-setup", bench.setup, "skip the object set-up comparison with CH(OWS) by qhull");
  bench_command->add_option("--setup-timeout", bench.setup_timeout_s, "seconds allowed for CH(OWS) by qhull")->default_val(60);
  bench_command->add_option("--setup-memory", bench.setup_memory_mib, "MiB allowed for CH(OWS) by qhull")->default_val(8192);
  bench_command
      ->add_option("--max-candidates", bench.max_candidates,
                   "stop sampling after this many candidates (default 1000 per grasp)")
      ->excludes("--grasp-file");

  PlanArguments plan;
  CLI::App* plan_command = addPlanCommand(app, plan);
  SurfaceArguments surface;
  CLI::App* surface_command = addSurfaceCommand(app, surface);
  CompareArguments compare;
  CLI::App* compare_command = addCompareCommand(app, compare);
  RobustArguments robust;
  CLI::App* robust_command = addRobustCommand(app, robust);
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
    if (robust_command->parsed()) return runRobust(robust);
  } catch (const graspq::InputError& error) {
    std::cerr << "graspq: error: " << error.what() << "\n";
    return 1;
  } catch (const std::exception& error) {
    std::cerr << "graspq: internal error: " << error.what() << "\n";
    return 3;
  }
  return 0;
}

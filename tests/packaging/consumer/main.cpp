// Loads a mesh, evaluates the grasp with the given id from a grasp file and prints its Q1 and Q_OWS:
// consumer MESH GRASPS.jsonl ID
#include <cstdio>
#include <exception>
#include <string>

#include "graspq/grasp/grasp_file.h"
#include "graspq/grasp/grasped_object.h"
#include "graspq/mesh/load_mesh.h"

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: consumer MESH GRASPS.jsonl ID\n");
    return 2;
  }
  try {
    const graspq::GraspedObject object(graspq::loadMesh(argv[1]).mesh);
    for (const graspq::GraspLine& line : graspq::readGraspFile(argv[2])) {
      if (!line.grasp || line.id != argv[3]) continue;
      const graspq::GraspQuality q = object.evaluate(line.grasp->contacts, graspq::EvaluationOptions{});
      std::printf("%s: force_closure %d Q1 %.6f Q_OWS %.6f\n", argv[3], q.force_closure ? 1 : 0, q.q1, q.qows);
      return 0;
    }
    std::fprintf(stderr, "consumer: no grasp '%s' in %s\n", argv[3], argv[2]);
  } catch (const std::exception& error) {
    std::fprintf(stderr, "consumer: %s\n", error.what());
  }
  return 1;
}

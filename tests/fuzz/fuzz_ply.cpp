// libFuzzer harness: the PLY reader (ASCII and both binary byte orders).
#include "fuzz_mesh.h"

GRASPQ_MESH_FUZZER(graspq::readPlyData(bytes, "fuzz.ply"), "fuzz.ply")

// libFuzzer harness: the OBJ reader.
#include "fuzz_mesh.h"

GRASPQ_MESH_FUZZER(graspq::readObjData(bytes, "fuzz.obj"), "fuzz.obj")

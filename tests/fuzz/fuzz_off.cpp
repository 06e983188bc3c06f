// libFuzzer harness: the OFF reader.
#include "fuzz_mesh.h"

GRASPQ_MESH_FUZZER(graspq::readOffData(bytes, "fuzz.off"), "fuzz.off")

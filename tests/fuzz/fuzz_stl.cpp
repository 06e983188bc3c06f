// libFuzzer harness: the STL reader, strict and lenient (the first byte's low bit chooses, so
// that both see every kind of input).
#include "fuzz_mesh.h"

GRASPQ_MESH_FUZZER(graspq::readStlData(bytes, "fuzz.stl",
                                       graspq::MeshLoadOptions{.strict_stl = size > 0 && (data[0] & 1) == 0}),
                   "fuzz.stl")

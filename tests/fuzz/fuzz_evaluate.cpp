// libFuzzer harness: GraspedObject::evaluate on fuzzed contacts, friction and cone edges, by the
// support method and by brute (qhull), on a 6 x 4 x 3 box (evaluate_input.h). Evaluation may
// throw InputError (an invalid contact or friction model) and must otherwise return a status,
// with finite, non-negative metrics when that status is ok.
#include "evaluate_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  graspq::fuzz::evaluateFuzzInput(data, size);
  return 0;
}

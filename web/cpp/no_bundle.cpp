// Built instead of the generated page script when graspq is configured without the viewer
// (GRASPQ_BUILD_VIEWER OFF, or no npm): `graspq view` and graspq.view() then fail with a message.
#include <cstddef>

namespace graspq::view::detail {

extern const char* const kBundleChunks[];
extern const std::size_t kBundleChunkCount;
extern const char* const kThreeVersion;

const char* const kBundleChunks[] = {""};
const std::size_t kBundleChunkCount = 0;
const char* const kThreeVersion = "";

}  // namespace graspq::view::detail

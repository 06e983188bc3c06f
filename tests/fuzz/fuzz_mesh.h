// One libFuzzer entry point per mesh reader: the reader and validateMesh may throw InputError and
// nothing else (any other exception, a crash, a leak or undefined behaviour is a finding).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "graspq/mesh/mesh_readers.h"

#define GRASPQ_MESH_FUZZER(call, name)                                                      \
  extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {      \
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);                \
    try {                                                                                   \
      const graspq::LoadedMesh loaded = call;                                               \
      graspq::validateMesh(loaded.mesh, name);                                              \
    } catch (const graspq::InputError&) {                                                   \
    }                                                                                       \
    return 0;                                                                               \
  }

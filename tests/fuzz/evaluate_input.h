// The evaluate harness's input decoding and checks, shared by fuzz_evaluate.cpp and the replay of
// its regressions in the GoogleTest suite (fuzz_regressions_test.cpp).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "graspq/grasp/grasped_object.h"

namespace graspq::fuzz {

/// Takes bytes from the front of the input; past its end every value is 0.
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint64_t take(std::size_t count) {
    std::uint64_t value = 0;
    for (std::size_t i = 0; i < count; ++i) value = (value << 8) | (position_ < size_ ? data_[position_++] : 0);
    return value;
  }
  /// An integer in [low, high].
  int integer(int low, int high) { return low + static_cast<int>(take(1) % static_cast<std::uint64_t>(high - low + 1)); }
  /// A double in [-scale, scale] from 2 bytes, or (one time in 8) any 8-byte pattern: huge, tiny,
  /// infinite or NaN.
  double coordinate(double scale) {
    if (take(1) % 8 == 0) {
      const std::uint64_t bits = take(8);
      double value;
      std::memcpy(&value, &bits, sizeof value);
      return value;
    }
    return scale * (static_cast<double>(take(2)) / 32767.5 - 1.0);
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

/// A 6 x 4 x 3 box (metres), built once.
inline const GraspedObject& fuzzBox() {
  static const GraspedObject object = [] {
    MeshBuilder builder;
    int v[8];
    for (int i = 0; i < 8; ++i) {
      v[i] = builder.addVertex(i & 1 ? 0.03 : -0.03, i & 2 ? 0.02 : -0.02, i & 4 ? 0.015 : -0.015);
    }
    const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {1, 3, 7, 5}, {0, 4, 6, 2}};
    for (const auto& q : quads) {
      const int corners[4] = {v[q[0]], v[q[1]], v[q[2]], v[q[3]]};
      builder.addPolygon(corners);
    }
    return GraspedObject(builder.build());
  }();
  return object;
}

/// Thrown when an evaluation breaks its contract (the harness turns it into a crash).
struct ContractBroken : std::logic_error {
  using std::logic_error::logic_error;
};

inline void checkQuality(const GraspQuality& q) {
  if (q.status != QualityStatus::kOk) return;
  for (double value : {q.q1, q.qows}) {
    if (!(std::isfinite(value) && value >= 0.0)) throw ContractBroken("an ok status with a metric that is not finite and >= 0");
  }
}

/// Decodes contacts, friction and cone edges and evaluates them by support and (when the first
/// byte is odd) by brute. InputError is an accepted answer; ContractBroken or anything else is not.
inline void evaluateFuzzInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const bool brute = in.take(1) % 2 == 1;
  const int contact_count = in.integer(1, 6);
  FrictionModel model;
  model.cone_edges = in.integer(3, 12);
  model.friction = in.take(1) % 4 == 0 ? in.coordinate(1e3) : 0.01 + std::abs(in.coordinate(2.0));
  std::vector<Contact> contacts;
  for (int i = 0; i < contact_count; ++i) {
    Contact c;
    for (int k = 0; k < 3; ++k) c.position[k] = in.coordinate(0.05);
    for (int k = 0; k < 3; ++k) c.normal[k] = in.coordinate(1.0);
    contacts.push_back(c);
  }
  EvaluationOptions options;
  options.method = Method::kSupport;
  options.friction = model;
  try {
    checkQuality(fuzzBox().evaluate(contacts, options));
    if (brute) {
      options.method = Method::kBrute;
      checkQuality(fuzzBox().evaluate(contacts, options));
    }
  } catch (const InputError&) {
  }
}

}  // namespace graspq::fuzz

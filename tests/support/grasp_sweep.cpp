#include "support/grasp_sweep.h"

#include <cstdlib>

namespace graspq::testing {

std::string_view toString(Degeneracy degeneracy) {
  switch (degeneracy) {
    case Degeneracy::kNone: return "random";
    case Degeneracy::kTwoContacts: return "two contacts";
    case Degeneracy::kCoplanar: return "coplanar contacts";
    case Degeneracy::kRepeated: return "repeated contacts";
    case Degeneracy::kParallelNormals: return "parallel normals";
    case Degeneracy::kOnePoint: return "contacts at one point";
  }
  return "?";
}

std::vector<Contact> sweepGrasp(const SurfaceSampler& sampler, int n, Degeneracy degeneracy, std::mt19937_64& random) {
  if (degeneracy == Degeneracy::kTwoContacts) n = 2;
  if (degeneracy == Degeneracy::kCoplanar) n = std::max(n, 3);
  if (degeneracy == Degeneracy::kRepeated) n = std::max(n, 2);
  std::vector<Contact> contacts;
  for (int i = 0; i < n; ++i) {
    const SurfacePoint p = sampler.sample(random);
    contacts.push_back({p.position, p.normal});
  }
  switch (degeneracy) {
    case Degeneracy::kNone:
    case Degeneracy::kTwoContacts: break;
    case Degeneracy::kCoplanar: {
      const Eigen::Vector3d origin = contacts[0].position;
      const Eigen::Vector3d normal = (contacts[1].position - origin).cross(contacts[2].position - origin);
      if (normal.norm() < 1e-12) break;  // the three are collinear: already degenerate
      const Eigen::Vector3d unit = normal.normalized();
      for (Contact& c : contacts) c.position -= unit.dot(c.position - origin) * unit;
      break;
    }
    case Degeneracy::kRepeated:
      for (int i = n / 2; i < n; ++i) contacts[i] = contacts[i - n / 2];
      break;
    case Degeneracy::kParallelNormals:
      for (int i = 1; i < n; ++i) contacts[i].normal = (random() % 2 ? 1.0 : -1.0) * contacts[0].normal;
      break;
    case Degeneracy::kOnePoint:
      for (Contact& c : contacts) c.position = contacts[0].position;
      break;
  }
  return contacts;
}

std::size_t sweepSize(const char* variable, std::size_t fallback) {
  const char* text = std::getenv(variable);
  return text != nullptr ? static_cast<std::size_t>(std::strtoull(text, nullptr, 10)) : fallback;
}

}  // namespace graspq::testing

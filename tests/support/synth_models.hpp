// SPDX-License-Identifier: MPL-2.0
#pragma once
// Small, coarse synthetic person models for the synth tests, built once per process.

#include <descry/synth/sequence.hpp>
#include <map>

namespace descry::test {

using namespace descry::synth;

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool sanitized = true;  // ~30x slower: one person model serves every test
#else
inline constexpr bool sanitized = false;
#endif
// Small, coarse models keep the suite fast.
inline const PersonModel& model(int i) {
  if (sanitized) i = 1;
  static std::map<int, PersonModel> cache;
  auto it = cache.find(i);
  if (it == cache.end()) {
    PersonModelOptions o;
    o.vertices = 250;
    o.mesh.max_cell = 0.025;
    o.mesh.oversampling = 1;
    o.mesh.relax_iterations = 1;
    it = cache.emplace(i, make_person_model(person(i), o)).first;
  }
  return it->second;
}

}  // namespace descry::test

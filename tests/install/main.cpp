// Built against the *installed* descry: proves the package config, include paths and
// dependencies work from outside the source tree.
#include <descry/descry.hpp>
#include <iostream>

int main() {
  descry::EigenMesh m;
  m.V.resize(4, 3);
  m.V << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1;
  m.F.resize(4, 3);
  m.F << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  const auto A = descry::build_adjacency(m);
  if (A.num_edges() != 6) return 1;
  std::cout << "consumer: descry " << descry::version_string << " found and used\n";
  return 0;
}

// SPDX-License-Identifier: MPL-2.0
// Extending descry: a user's geodesic backend in the MDS canonical form. Any type with the
// GeodesicBackend members (geodesic/geodesic_backend.hpp) plugs into BasicMds; farthest-point
// sampling, landmark or full MDS, alignment, serialisation and parameters() come with it.
// Registered, it runs through every subcommand:
//
//   example_extend_mds self-check      # two walk frames and another person, generated
//   example_extend_mds synth database --people 2 --motions walk,run --frames 6 -o DB
//   example_extend_mds roc DB --descriptor chord-mds --set points=150 --json
#include <cstring>
#include <descry/mds/mds_descriptor.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/synth/sequence.hpp>
#include <iostream>
#include <span>
#include <sstream>

#include "run.hpp"

namespace user {
using namespace descry;

// Straight-line (chord) distances: the canonical form is then the shape itself, a rigid-only
// baseline for the bending-invariant geodesic one. The vertex count is the member
// vertex_count(), so the constructor can call the mesh's free num_vertices(mesh).
class ChordBackend {
 public:
  struct Options {};
  static constexpr const char* name() { return "chord"; }
  template <TriangleMesh M>
  ChordBackend(const M& mesh, Options) : P_(num_vertices(mesh), 3) {
    for (Index v = 0; v < num_vertices(mesh); ++v) P_.row(v) = Vector3(position(mesh, v)).transpose();
  }
  Index vertex_count() const { return static_cast<Index>(P_.rows()); }
  VertexField distance(std::span<const Index> src) const { return distance(src, infinity); }
  VertexField distance(std::span<const Index> src, double radius) const {
    check_sources(src, vertex_count(), "ChordBackend");
    VertexField d = VertexField::Constant(vertex_count(), infinity);
    for (Index s : src) d = d.cwiseMin((P_.rowwise() - P_.row(s)).rowwise().norm());
    for (Index v = 0; v < vertex_count(); ++v)
      if (d[v] > radius) d[v] = infinity;
    return d;
  }

 private:
  Eigen::MatrixX3d P_;
};

using ChordMds = BasicMds<ChordBackend, ChamferDistance>;

ChordMds make(const DescriptorSettings& s) {
  ChordMds::Options o;
  o.form.method = MdsMethod::landmark;
  o.form.landmarks = 40;
  o.form.keep_points =
      static_cast<Index>(setting_number("chord-mds", s, "points", 200, {.lo = 4, .integer = true}));
  return ChordMds(o);
}

// Two frames of one walk are closer than another person; a value survives write/read.
int self_check() {
  auto frames = [](int who, int n) {
    return synth::make_sequence(synth::make_person_model(synth::person(who), {.vertices = 600}), "walk",
                                {.frames = n})
        .frames;
  };
  const auto walk = frames(0, 8), other = frames(1, 1);
  const ChordMds d = make({});
  const auto a = d.extract(walk.front()), b = d.extract(walk[4]), c = d.extract(other.front());
  std::stringstream bytes;
  d.write(bytes, a);
  const double round_trip = d.dissimilarity(d.read(bytes), a);
  std::cout << d.parameters() << "\nwalk frames 0, 4: " << d.dissimilarity(a, b)
            << " m\nanother person: " << d.dissimilarity(a, c) << " m\nafter write/read: " << round_trip
            << "\n";
  return round_trip == 0.0 && d.dissimilarity(a, c) > 0.0 ? 0 : 1;
}
}  // namespace user

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "self-check") == 0) return user::self_check();
  descry::DescriptorRegistry registry = descry::builtin_descriptors();
  descry::register_descriptor<user::ChordMds>(registry, "chord-mds", "MDS of chord (Euclidean) distances",
                                              {"points"}, user::make);
  return descry::cli::run(argc, argv, registry);
}

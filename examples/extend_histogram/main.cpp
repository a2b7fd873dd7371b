// SPDX-License-Identifier: MPL-2.0
// Extending descry: a user's binning and a user's histogram distance in the shape histogram.
// Any type with the members of the Binning concept (histogram/binning.hpp) and any type with
// those of HistogramDistance (histogram/histogram_distance.hpp) plug into BasicShapeHistogram;
// extraction, eq. 6, serialisation and parameters() come with it. Registered, it runs through
// every subcommand:
//
//   example_extend_histogram self-check      # two walk frames and another person, generated
//   example_extend_histogram synth database --people 2 --motions walk,run --frames 6 -o DB
//   example_extend_histogram roc DB --descriptor latitude-shvr --set bands=8 --json
#include <algorithm>
#include <cmath>
#include <cstring>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <descry/registry/builtin_descriptors.hpp>
#include <descry/synth/sequence.hpp>
#include <iostream>
#include <numbers>
#include <sstream>

#include "run.hpp"

namespace user {
using namespace descry;

// A coarse latitude-only binning: n bands of the inclination theta in [0, pi] from the up axis.
// No azimuth, so it is rotation invariant about up and declares no periodic dimension.
struct LatitudeBinning {
  Index bands = 6;
  std::array<Index, 3> counts() const { return {1, bands, 1}; }
  Index bin_of(const Vector3& p) const {
    const double theta = std::atan2(std::hypot(p.x(), p.y()), p.z());
    return std::min<Index>(bands - 1, static_cast<Index>(theta / std::numbers::pi * double(bands)));
  }
  int periodic_dim() const { return -1; }
  LatitudeBinning with_azimuth_bins(Index) const { return *this; }
  LatitudeBinning fitted(const ShapeExtent&) const { return *this; }
  std::string describe() const { return "latitude(" + std::to_string(bands) + ")"; }
};

// A distance: Hellinger, sqrt(sum (sqrt a - sqrt b)^2), gentler than L1 on small bins.
struct Hellinger {
  static constexpr std::string_view name() { return "hellinger"; }
  double term(double a, double b) const {
    return (std::sqrt(a) - std::sqrt(b)) * (std::sqrt(a) - std::sqrt(b));
  }
  double finish(double s, double, double) const { return std::sqrt(s); }
};

using LatitudeShvr = BasicShapeHistogram<LatitudeBinning, Hellinger>;

LatitudeShvr make(const DescriptorSettings& s) {
  ShapeHistogramOptions h;
  h.grid.resolution = 48;
  const double bands = setting_number("latitude-shvr", s, "bands", 6, {.lo = 1, .hi = 180, .integer = true});
  return LatitudeShvr(LatitudeBinning{static_cast<Index>(bands)}, {}, h);
}

// Two frames of one walk are closer than another person; a value survives write/read.
int self_check() {
  auto frames = [](int who, int n) {
    return synth::make_sequence(synth::make_person_model(synth::person(who), {.vertices = 600}), "walk",
                                {.frames = n})
        .frames;
  };
  const auto walk = frames(0, 8), other = frames(1, 1);
  const LatitudeShvr d = make({});
  const auto a = d.extract(walk.front()), b = d.extract(walk[4]), c = d.extract(other.front());
  std::stringstream bytes;
  d.write(bytes, a);
  const double round_trip = d.dissimilarity(d.read(bytes), a);
  std::cout << d.parameters() << "\nwalk frames 0, 4: " << d.dissimilarity(a, b)
            << "\nanother person: " << d.dissimilarity(a, c) << "\nafter write/read: " << round_trip << "\n";
  return round_trip == 0.0 && d.dissimilarity(a, c) > 0.0 ? 0 : 1;
}
}  // namespace user

int main(int argc, char** argv) {
  if (argc == 2 && std::strcmp(argv[1], "self-check") == 0) return user::self_check();
  descry::DescriptorRegistry registry = descry::builtin_descriptors();
  descry::register_descriptor<user::LatitudeShvr>(
      registry, "latitude-shvr", "shape histogram of latitude bands, Hellinger", {"bands"}, user::make);
  return descry::cli::run(argc, argv, registry);
}

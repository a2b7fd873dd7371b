// SPDX-License-Identifier: MPL-2.0
// `descry distance A B --descriptor NAME [--metric l1|l2|chi2] [--json]`: the dissimilarity of
// two meshes under one descriptor.

#include <CLI/CLI.hpp>
#include <chrono>
#include <descry/amrg/amrg_descriptor.hpp>
#include <descry/histogram/shape_histogram_descriptor.hpp>
#include <descry/io/read_mesh.hpp>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

struct DistanceArgs {
  std::string a, b;
  DescriptorArgs d;
  bool json = false;
};

inline void run_distance(const DistanceArgs& args) {
  const AnyDescriptor d = make_descriptor(args.d);
  // --cache: the two values are read from and stored in the cache, like every sequence
  // subcommand's (an unusable folder is refused before any work).
  const std::unique_ptr<DescriptorCache> cache = open_cache(args.d);
  auto value_of = [&](const std::string& path) {
    auto compute = [&] { return d.extract(read_mesh(path)); };
    return cache ? cache->get_or_compute(d, path, compute) : compute();
  };
  const auto t0 = std::chrono::steady_clock::now();
  const AnyDescriptorValue va = value_of(args.a), vb = value_of(args.b);
  const double t_extract = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  json j;
  j["descriptor"] = d.name();
  j["parameters"] = d.parameters();
  j["distance"] = d.dissimilarity(va, vb);
  // The richer APIs: the best rotation of SHvr (eq. 6 with p = A, q = B) and the aMRG's SIM.
  if (const auto* sh = d.target<ShapeHistogramDescriptor>()) {
    const RotationMatch m =
        sh->match(va.get<ShapeHistogramDescriptor::Value>(), vb.get<ShapeHistogramDescriptor::Value>());
    j["angle_deg"] = m.angle_deg;
    j["distance_ab"] = m.distance;
  }
  if (const auto* am = d.target<AmrgDescriptor>())
    j["similarity"] = am->similarity(va.get<AmrgDescriptor::Value>(), vb.get<AmrgDescriptor::Value>());
  j["extract_seconds"] = t_extract;
  j["distance_seconds"] = seconds_since(t1);
  check_finite(j);
  if (args.json) {
    print_json(j);
    return;
  }
  std::cout << std::setprecision(8) << args.a << " vs " << args.b << " (" << d.name() << "): distance "
            << j["distance"].get<double>();
  if (j.contains("angle_deg")) std::cout << ", best rotation " << j["angle_deg"].get<double>() << " deg";
  if (j.contains("similarity")) std::cout << ", similarity " << j["similarity"].get<double>();
  std::cout << "\n";
}

}  // namespace descry::cli

void register_cmd_distance(CLI::App& app) {
  auto args = std::make_shared<descry::cli::DistanceArgs>();
  CLI::App* sub =
      app.add_subcommand("distance", "Dissimilarity of two meshes under a descriptor (0: same shape)");
  sub->add_option("a", args->a, "first mesh file")->required();
  sub->add_option("b", args->b, "second mesh file")->required();
  descry::cli::add_descriptor_options(sub, args->d);
  sub->add_flag("--json", args->json,
                "machine-readable output: descriptor, parameters, distance, timings; shvr "
                "adds angle_deg (rotate B by it about the vertical to match A) and "
                "distance_ab (eq. 6 in that order), amrg adds similarity (SIM, eq. 10)");
  sub->callback([args] { descry::cli::run_distance(*args); });
}

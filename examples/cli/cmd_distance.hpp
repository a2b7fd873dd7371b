// SPDX-License-Identifier: MPL-2.0
#pragma once
// `descry distance A B --descriptor NAME [--metric l1|l2|chi2] [--json]`: the dissimilarity of
// two meshes under one descriptor.

#include <CLI/CLI.hpp>

#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include <descry/io/read_mesh.hpp>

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
  const EigenMesh ma = read_mesh(args.a), mb = read_mesh(args.b);
  const auto t0 = std::chrono::steady_clock::now();
  const AnyDescriptorValue va = d.extract(ma), vb = d.extract(mb);
  const double t_extract = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  json j;
  j["descriptor"] = d.name();
  j["parameters"] = d.parameters();
  j["distance"] = d.dissimilarity(va, vb);
  j["extract_seconds"] = t_extract;
  j["distance_seconds"] = seconds_since(t1);
  if (args.json) {
    print_json(j);
    return;
  }
  std::cout << std::setprecision(8) << args.a << " vs " << args.b << " (" << d.name() << "): distance "
            << j["distance"].get<double>() << "\n";
}

}  // namespace descry::cli

inline void register_cmd_distance(CLI::App& app) {
  auto args = std::make_shared<descry::cli::DistanceArgs>();
  CLI::App* sub = app.add_subcommand("distance", "Dissimilarity of two meshes under a descriptor (0: same shape)");
  sub->add_option("a", args->a, "first mesh file")->required();
  sub->add_option("b", args->b, "second mesh file")->required();
  descry::cli::add_descriptor_options(sub, args->d);
  sub->add_flag("--json", args->json, "machine-readable output: descriptor, parameters, distance, timings");
  sub->callback([args] { descry::cli::run_distance(*args); });
}

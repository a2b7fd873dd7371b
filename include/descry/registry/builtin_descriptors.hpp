// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// `builtin_descriptors()`: a DescriptorRegistry (descriptor/registry.hpp) holding every
/// descriptor descry ships, each with its `--set` keys: "extent", "amrg", "shvr", "sph", "mds",
/// "srg". This header is the top layer: it includes every descriptor.

#include <algorithm>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "descry/amrg/amrg_descriptor.hpp"
#include "descry/descriptor/any_descriptor.hpp"
#include "descry/descriptor/descriptor.hpp"
#include "descry/descriptor/extent.hpp"
#include "descry/descriptor/registry.hpp"
#include "descry/histogram/shape_histogram_descriptor.hpp"
#include "descry/histogram/spherical_harmonic_descriptor.hpp"
#include "descry/mds/mds_descriptor.hpp"
#include "descry/srg/srg_descriptor.hpp"

namespace descry {

static_assert(Descriptor<ExtentDescriptor> && Descriptor<AmrgDescriptor> &&
              Descriptor<ShapeHistogramDescriptor> && Descriptor<SphericalHarmonicDescriptor> &&
              Descriptor<MdsDescriptor> && Descriptor<SrgDescriptor> &&
              Descriptor<BasicSrgDescriptor<AllPairsSum>>);

namespace detail {

/// The aMRG's `--set` keys beyond resolution, c and threads (see apply_amrg_settings).
inline std::set<std::string> amrg_setting_names() {
  return {"hilaga",
          "w",
          "volume",
          "cord_length",
          "cord_angle_1",
          "cord_angle_2",
          "curvature",
          "orientation",
          "scored",
          "same_end_status",
          "same_neighbour_counts",
          "same_end_node_counts",
          "max_group",
          "diffusion",
          "min_leaf_area"};
}

/// `scored=0,1,2` (or `all`): the resolutions summed into SIM, each an integer in [0, R], no
/// repeats; the full list 0..R is stored as "all" (empty), so it keys caches like the default.
inline std::vector<Index> parse_amrg_scored(const std::string& text, Index R) {
  const std::string what = "descriptor 'amrg': setting scored='" + text + "'";
  std::string range = "[0, ";
  range += std::to_string(R) + "]";
  if (text == "all") return {};
  std::vector<Index> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(',', start), text.size());
    const std::string item = text.substr(start, end - start);
    const bool digits = !item.empty() && item.size() < 4 &&
                        std::all_of(item.begin(), item.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (!digits || std::stoi(item) > R)
      throw InvalidArgument(what + " must be all or a comma-separated list of resolutions in " + range);
    const Index r = std::stoi(item);
    if (std::find(out.begin(), out.end(), r) != out.end())
      throw InvalidArgument(what + " lists resolution " + item + " twice");
    out.push_back(r);
    start = end + 1;
  }
  std::sort(out.begin(), out.end());
  if (static_cast<Index>(out.size()) == R + 1) out.clear();  // 0..R: the default, "all"
  return out;
}

/// The aMRG's attribute weights (each in [0, 1000], w in [0, 1]; not all 0), scored resolutions,
/// topology checks (0|1), Hilaga's max_group ([0, 64], < 2 disables groups) and the curvature
/// diffusion passes ([0, 1000]) from `s` into `o`; o.resolution must be set. Absent keys keep
/// o's values. \throws InvalidArgument naming the descriptor, the key and the allowed values.
inline void apply_amrg_settings(const DescriptorSettings& s, AmrgOptions& o) {
  AmrgWeights& w = o.weights;
  const SettingRange weight{.lo = 0, .hi = 1000};
  for (auto [key, field] :
       {std::pair{"hilaga", &w.hilaga}, std::pair{"volume", &w.volume},
        std::pair{"cord_length", &w.cord_length}, std::pair{"cord_angle_1", &w.cord_angle_1},
        std::pair{"cord_angle_2", &w.cord_angle_2}, std::pair{"curvature", &w.curvature},
        std::pair{"orientation", &w.orientation}})
    *field = setting_number("amrg", s, key, *field, weight);
  w.w = setting_number("amrg", s, "w", w.w, {.lo = 0, .hi = 1});
  if (!(w.hilaga + w.volume + w.cord_length + w.cord_angle_1 + w.cord_angle_2 + w.curvature + w.orientation >
        0))
    throw InvalidArgument(
        "descriptor 'amrg': the attribute weights hilaga, volume, cord_length, cord_angle_1, cord_angle_2, "
        "curvature and orientation must not all be 0");
  TopologyConsistency& t = o.matching.topology;
  const SettingRange flag{.lo = 0, .hi = 1, .integer = true};
  for (auto [key, field] : {std::pair{"same_end_status", &t.same_end_status},
                            std::pair{"same_neighbour_counts", &t.same_neighbour_counts},
                            std::pair{"same_end_node_counts", &t.same_end_node_counts}})
    *field = setting_number("amrg", s, key, *field ? 1 : 0, flag) != 0;
  o.matching.max_group =
      static_cast<Index>(setting_number("amrg", s, "max_group", static_cast<double>(o.matching.max_group),
                                        {.lo = 0, .hi = 64, .integer = true}));
  o.context.curvature.diffusion_passes = static_cast<Index>(
      setting_number("amrg", s, "diffusion", static_cast<double>(o.context.curvature.diffusion_passes),
                     {.lo = 0, .hi = 1000, .integer = true}));
  o.min_leaf_area =
      setting_number("amrg", s, "min_leaf_area", o.min_leaf_area, {.lo = 0, .hi = 1, .hi_open = true});
  if (auto it = s.find("scored"); it != s.end())
    o.matching.resolutions = parse_amrg_scored(it->second, o.resolution);
}

/// The aMRG's mu normalisation from `s` into `mu`: normalization=range|hilaga|fixed (default
/// range, eq. 9); fixed needs mu_lo and mu_hi (the reference range of the scale-free mu / A^{3/2},
/// finite, mu_lo < mu_hi), which apply to fixed only. \throws InvalidArgument naming the key.
inline void apply_amrg_normalization(const DescriptorSettings& s, IntegralGeodesicOptions& mu) {
  if (auto it = s.find("normalization"); it != s.end()) {
    if (it->second == "range")
      mu.normalization = MuNormalization::range;
    else if (it->second == "hilaga")
      mu.normalization = MuNormalization::hilaga;
    else if (it->second == "fixed")
      mu.normalization = MuNormalization::fixed;
    else
      throw InvalidArgument("descriptor 'amrg': setting normalization='" + it->second +
                            "' (choose range, hilaga or fixed)");
  }
  const bool lo = s.count("mu_lo") != 0, hi = s.count("mu_hi") != 0;
  if (mu.normalization != MuNormalization::fixed) {
    if (lo || hi)
      throw InvalidArgument(std::string("descriptor 'amrg': setting ") + (lo ? "mu_lo" : "mu_hi") +
                            " applies to normalization=fixed only");
    return;
  }
  if (!lo || !hi)
    throw InvalidArgument(std::string("descriptor 'amrg': normalization=fixed needs setting ") +
                          (lo ? "mu_hi" : "mu_lo") + " (the reference range of mu / A^1.5)");
  mu.reference.lo = setting_number("amrg", s, "mu_lo", 0);
  mu.reference.hi = setting_number("amrg", s, "mu_hi", 0);
  if (!(mu.reference.hi > mu.reference.lo))
    throw InvalidArgument("descriptor 'amrg': setting mu_hi='" + s.at("mu_hi") + "' must exceed mu_lo='" +
                          s.at("mu_lo") + "'");
}

/// The registry's "mds" factory. \throws InvalidArgument for a bad or unknown setting.
inline AnyDescriptor make_mds_descriptor(const DescriptorSettings& s) {
  check_settings("mds", s, {"distance", "points", "landmarks", "backend", "alignment", "method", "threads"});
  MdsDescriptorOptions o;
  if (auto it = s.find("distance"); it != s.end()) {
    if (it->second == "hausdorff")
      o.distance = MdsDistance::hausdorff;
    else if (it->second == "chamfer")
      o.distance = MdsDistance::chamfer;
    else
      throw InvalidArgument("mds: distance='" + it->second + "' (choose hausdorff or chamfer)");
  }
  if (auto it = s.find("alignment"); it != s.end()) {
    if (it->second == "none")
      o.alignment.method = AlignmentMethod::none;
    else if (it->second == "pca")
      o.alignment.method = AlignmentMethod::principal_axes;
    else if (it->second == "icp")
      o.alignment.method = AlignmentMethod::principal_axes_icp;
    else
      throw InvalidArgument("mds: alignment='" + it->second + "' (choose none, pca or icp)");
  }
  if (auto it = s.find("backend"); it != s.end()) o.form.backend = parse_geodesic_method(it->second);
  if (auto it = s.find("method"); it != s.end()) {
    if (it->second == "auto")
      o.form.method = MdsMethod::automatic;
    else if (it->second == "full")
      o.form.method = MdsMethod::full;
    else if (it->second == "landmark")
      o.form.method = MdsMethod::landmark;
    else
      throw InvalidArgument("mds: method='" + it->second + "' (choose auto, full or landmark)");
  }
  o.form.keep_points =
      static_cast<Index>(setting_number("mds", s, "points", o.form.keep_points, {0, 1e9, false, true}));
  o.form.landmarks =
      static_cast<Index>(setting_number("mds", s, "landmarks", o.form.landmarks, {4, 1e9, false, true}));
  o.form.threads =
      static_cast<unsigned>(setting_number("mds", s, "threads", 1, {.lo = 0, .hi = 1024, .integer = true}));
  return AnyDescriptor(MdsDescriptor(o));
}

/// The registry's "srg" factory. \throws InvalidArgument for a bad or unknown setting.
inline AnyDescriptor make_srg_descriptor(const DescriptorSettings& s) {
  check_settings("srg", s,
                 {"levels", "prune", "matching", "dummy", "mean", "endpoint_area", "min_branch_length",
                  "min_branch_area", "contract_chains", "interior_extrema", "weight_area", "weight_node_path",
                  "weight_centroid_path"});
  SpectralReebGraphOptions o;
  o.levels = static_cast<Index>(
      setting_number("srg", s, "levels", o.levels, {.lo = 1, .hi = 100000, .integer = true}));
  o.prune = setting_number("srg", s, "prune", 1, {.lo = 0, .hi = 1, .integer = true}) != 0;
  const SettingRange fraction{.lo = 0, .hi = 1, .hi_open = true}, flag{.lo = 0, .hi = 1, .integer = true};
  o.pruning.min_branch_length =
      setting_number("srg", s, "min_branch_length", o.pruning.min_branch_length, fraction);
  o.pruning.min_branch_area =
      setting_number("srg", s, "min_branch_area", o.pruning.min_branch_area, fraction);
  o.pruning.contract_chains =
      setting_number("srg", s, "contract_chains", o.pruning.contract_chains ? 1 : 0, flag) != 0;
  o.interior_extrema = setting_number("srg", s, "interior_extrema", o.interior_extrema ? 1 : 0, flag) != 0;
  detail::EndpointWeights weights = {1, 1, 1};
  const SettingRange weight{.lo = 0, .hi = 1000};
  weights[0] = setting_number("srg", s, "weight_area", 1, weight);
  weights[1] = setting_number("srg", s, "weight_node_path", 1, weight);
  weights[2] = setting_number("srg", s, "weight_centroid_path", 1, weight);
  if (!(weights[0] + weights[1] + weights[2] > 0))
    throw InvalidArgument(
        "descriptor 'srg': the feature weights weight_area, weight_node_path and weight_centroid_path must "
        "not all be 0");
  if (auto it = s.find("endpoint_area"); it != s.end()) {
    if (it->second == "branch")
      o.endpoint_area = EndpointAreaReading::branch;
    else if (it->second == "triangles")
      o.endpoint_area = EndpointAreaReading::triangles;
    else
      throw InvalidArgument("srg: endpoint_area='" + it->second + "' (choose branch or triangles)");
  }
  const auto m = s.find("matching");
  const std::string matching = m == s.end() ? "assignment" : m->second;
  const bool dummy = setting_number("srg", s, "dummy", 1, {.lo = 0, .hi = 1, .integer = true}) != 0;
  const bool mean = setting_number("srg", s, "mean", 0, {.lo = 0, .hi = 1, .integer = true}) != 0;
  if (matching == "assignment") {
    if (s.count("mean")) throw InvalidArgument("srg: setting mean applies to matching=all-pairs only");
    return AnyDescriptor(SrgDescriptor(o, AssignmentMatching{dummy, weights}));
  }
  if (matching == "all-pairs") {
    if (s.count("dummy")) throw InvalidArgument("srg: setting dummy applies to matching=assignment only");
    return AnyDescriptor(BasicSrgDescriptor<AllPairsSum>(o, AllPairsSum{mean, weights}));
  }
  throw InvalidArgument("srg: matching='" + matching + "' (choose assignment or all-pairs)");
}

}  // namespace detail

/// A registry with every descriptor descry ships.
inline DescriptorRegistry builtin_descriptors() {
  DescriptorRegistry r;
  r.add(
      "extent",
      [](const DescriptorSettings& s) {
        check_settings("extent", s, {});
        return AnyDescriptor(ExtentDescriptor{});
      },
      "baseline: vertical extent and horizontal spread of the vertices");
  // Sequence code parallelises over frames, so descriptors run single-threaded by default
  // (setting threads=0 uses every core inside one extraction, e.g. for `descry distance`).
  r.add(
      "amrg",
      [](const DescriptorSettings& s) {
        std::set<std::string> keys = detail::amrg_setting_names();
        keys.insert({"resolution", "c", "threads", "normalization", "mu_lo", "mu_hi"});
        check_settings("amrg", s, keys);
        AmrgOptions o;
        o.resolution =
            static_cast<Index>(setting_number("amrg", s, "resolution", static_cast<double>(o.resolution),
                                              {.lo = 0, .hi = 10, .integer = true}));
        o.mu.c = setting_number("amrg", s, "c", o.mu.c, {.lo = 0, .hi = 1, .lo_open = true});
        o.mu.threads = static_cast<unsigned>(
            setting_number("amrg", s, "threads", 1, {.lo = 0, .hi = 1024, .integer = true}));
        detail::apply_amrg_normalization(s, o.mu);
        detail::apply_amrg_settings(s, o);
        return AnyDescriptor(AmrgDescriptor(o));
      },
      "augmented multi-resolution Reeb graph (Tung & Schmitt), 1 - SIM; settings resolution (R, default 1), "
      "c, threads, attribute weights hilaga (0.4), w (a vs l, 0.5), volume (0.1), cord_length (0.15), "
      "cord_angle_1 (0.1), cord_angle_2 (0.1), curvature (0.15), orientation (0: off), scored (all|0,1,..), "
      "same_end_status (0|1, 1), same_neighbour_counts (0|1, 0), same_end_node_counts (0|1, 0), max_group "
      "(5), diffusion (10), normalization (range|hilaga|fixed, range), mu_lo and mu_hi (fixed: reference "
      "range of mu / A^1.5), min_leaf_area (share of the area below which finest leaves are flattened, "
      "0.003; 0: "
      "off)");
  r.add(
      "shvr",
      [](const DescriptorSettings& s) {
        const auto names = shvr_setting_names();
        check_settings("shvr", s, std::set<std::string>(names.begin(), names.end()));
        ShapeHistogramDescriptorOptions o;
        for (const auto& [k, v] : s) apply_shvr_setting(o, k, v);
        return AnyDescriptor(ShapeHistogramDescriptor(o));
      },
      "rotated volumetric spherical shape histogram (eq. 1-6); settings metric (l1|l2|chi2|intersection), "
      "bins, "
      "rmax, grid, cell, ...");
  r.add(
      "sph",
      [](const DescriptorSettings& s) {
        const auto names = sph_setting_names();
        check_settings("sph", s, std::set<std::string>(names.begin(), names.end()));
        SphericalHarmonicDescriptorOptions o;
        for (const auto& [k, v] : s) apply_sph_setting(o, k, v);
        return AnyDescriptor(SphericalHarmonicDescriptor(o));
      },
      "rotation-invariant spherical-harmonic descriptor (Kazhdan, Funkhouser & Rusinkiewicz 2003), L2; "
      "settings "
      "radii, bands, rmax, scale, grid, smooth, ...");
  r.add("mds", detail::make_mds_descriptor,
        "MDS canonical form + aligned Hausdorff distance (eq. 7-8); settings distance (hausdorff|chamfer), "
        "points, landmarks, backend (fmm|dijkstra|heat), alignment (none|pca|icp), method "
        "(auto|full|landmark), threads");
  r.add(
      "srg", detail::make_srg_descriptor,
      "spectral Reeb graph endpoint features (Mohamed & Ben Hamza); settings levels (K), prune (0|1), "
      "matching (assignment|all-pairs: eq. 6 as printed), dummy (0|1, unmatched endpoints cost ||w||), mean "
      "(0|1), endpoint_area (branch|triangles), min_branch_length (0.04), min_branch_area (0.01), "
      "contract_chains (0|1), interior_extrema (0|1), weight_area, weight_node_path, weight_centroid_path "
      "(feature weights, 1 each)");
  return r;
}

}  // namespace descry

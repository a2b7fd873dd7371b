// SPDX-License-Identifier: MPL-2.0
// `descry matrix SEQ_A [SEQ_B] --descriptor NAME [--window NT] [-o S.npy] [--csv S.csv]
//  [--png S.png] [--json]`: the frame-to-frame (and time-filtered) dissimilarity matrix of one
// sequence against itself or against another.

#include <CLI/CLI.hpp>
#include <chrono>
#include <descry/sequence/csv.hpp>
#include <descry/sequence/matrix_image.hpp>
#include <descry/sequence/npy.hpp>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

struct MatrixArgs {
  std::string a, b;
  DescriptorArgs d;
  FilterArgs filter;
  std::string npy, csv, png, colormap = "gray";
  int scale = 1;
  bool values = false, json = false, dry_run = false;
};

/// Dissimilarity evaluations of an a x b matrix (the upper triangle and diagonal of a self one).
inline std::uint64_t matrix_pairs(std::uint64_t a, std::uint64_t b, bool self) {
  return self ? ResourceBudget::product({a, a + 1}) / 2 : ResourceBudget::product({a, b});
}

/// Bytes of the PNG of a rows x cols matrix at `scale` pixels per entry: the RGB pixels, the
/// filtered rows, the deflate stream and the file image (about four copies).
inline std::uint64_t png_bytes(std::uint64_t rows, std::uint64_t cols, std::uint64_t scale) {
  return ResourceBudget::product({rows, scale, cols, scale, 3 * 4});
}

inline void run_matrix(const MatrixArgs& args) {
  const AnyDescriptor d = make_descriptor(args.d);
  const Colormap cmap = parse_colormap(args.colormap);
  const Sequence sa = Sequence::from_folder(args.a);
  std::optional<Sequence> sb;
  if (!args.b.empty()) sb = Sequence::from_folder(args.b);
  const std::uint64_t na = sa.size(), nb = sb ? sb->size() : sa.size();
  // Everything sized by the folders, checked before the first frame is read.
  WorkPrediction w;
  w.frames = na + (sb ? nb : 0);
  w.extractions = w.frames;
  w.pairs = matrix_pairs(na, nb, !sb);
  const std::uint64_t descriptors = ResourceBudget::bytes_of(w.frames, descriptor_value_bytes(d));
  const std::uint64_t matrices = frame_matrix_bytes(na, nb, args.values && args.json);
  const std::uint64_t png = args.png.empty() ? 0 : png_bytes(na, nb, static_cast<std::uint64_t>(args.scale));
  w.bytes = add_bytes(add_bytes(descriptors, matrices), png);
  w.extra["descriptor"] = d.name();
  w.extra["sequence_a"] = sa.name();
  w.extra["sequence_b"] = sb ? sb->name() : sa.name();
  w.extra["rows"] = na;
  w.extra["cols"] = nb;
  if (args.dry_run) {
    w.print(args.json);
    return;
  }
  budget().require(descriptors,
                   "the " + d.name() + " descriptors of " + std::to_string(w.frames) + " frames");
  budget().require(matrices,
                   "a " + std::to_string(na) + " x " + std::to_string(nb) + " dissimilarity matrix");
  if (!args.png.empty())
    budget().require(png, "--png of a " + std::to_string(na) + " x " + std::to_string(nb) +
                              " matrix at --scale " + std::to_string(args.scale));
  const auto t0 = std::chrono::steady_clock::now();
  const auto va = sequence_descriptors(d, sa, args.d);
  std::vector<AnyDescriptorValue> vb;
  std::string nameb = sa.name();
  if (sb) {
    nameb = sb->name();
    vb = sequence_descriptors(d, *sb, args.d);
  }
  const double t_desc = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::MatrixXd S0 = frame_matrix(d, va, args.b.empty() ? nullptr : &vb, args.d);
  const Eigen::MatrixXd S = apply_filter(S0, args.filter);
  const double t_mat = seconds_since(t1);
  if (!S.allFinite())
    throw NumericalError("the dissimilarity matrix has non-finite entries; nothing written");
  if (!args.npy.empty()) write_npy(args.npy, S);
  if (!args.csv.empty()) write_csv(args.csv, S);
  if (!args.png.empty()) write_matrix_png(args.png, S, {.colormap = cmap, .scale = args.scale});
  json j;
  j["descriptor"] = d.name();
  j["parameters"] = d.parameters();
  j["sequence_a"] = sa.name();
  j["sequence_b"] = nameb;
  j["rows"] = S.rows();
  j["cols"] = S.cols();
  j["filter"] = filter_json(args.filter);
  j["min"] = S.size() ? S.minCoeff() : 0.0;
  j["max"] = S.size() ? S.maxCoeff() : 0.0;
  j["mean"] = S.size() ? S.mean() : 0.0;
  j["descriptor_seconds"] = t_desc;
  j["matrix_seconds"] = t_mat;
  if (!args.npy.empty()) j["npy"] = args.npy;
  if (!args.csv.empty()) j["csv"] = args.csv;
  if (!args.png.empty()) j["png"] = args.png;
  if (args.values) j["matrix"] = matrix_to_json(S);
  check_finite(j);
  if (args.json) {
    print_json(j);
    return;
  }
  std::cout << sa.name() << " x " << nameb << " (" << d.name() << ", " << filter_json(args.filter).dump()
            << "): " << S.rows() << " x " << S.cols() << ", min " << j["min"].get<double>() << ", max "
            << j["max"].get<double>() << ", mean " << j["mean"].get<double>() << "\n";
  if (args.values) std::cout << S << "\n";
}

}  // namespace descry::cli

void register_cmd_matrix(CLI::App& app) {
  auto args = std::make_shared<descry::cli::MatrixArgs>();
  CLI::App* sub = app.add_subcommand(
      "matrix",
      "Dissimilarity matrix s_ij = s(p_i, q_j) of the frames of sequence folder A against B (or A)");
  sub->add_option("seq_a", args->a, "folder of frames (mesh files, natural name order)")->required();
  sub->add_option("seq_b", args->b, "second folder (default: A itself, a symmetric self-similarity matrix)");
  descry::cli::add_descriptor_options(sub, args->d);
  descry::cli::add_filter_options(sub, args->filter);
  sub->add_option("-o,--npy", args->npy, "write the matrix as .npy (float64, numpy.load)");
  sub->add_option("--csv", args->csv, "write the matrix as CSV");
  sub->add_option("--png", args->png,
                  "write the matrix as a PNG image (row i = frame i of A, top to bottom)");
  sub->add_option("--colormap", args->colormap,
                  "PNG colours: gray (similar = dark), gray-inverted, viridis, hot");
  descry::cli::add_number(sub, "--scale", args->scale, descry::cli::at_least(1),
                          "PNG pixels per entry (with --png)");
  sub->add_flag("--dry-run", args->dry_run,
                "print the predicted work (frames, descriptor extractions, matrix "
                "pairs, memory) without computing");
  sub->add_flag("--values", args->values, "include the matrix itself (JSON key matrix, or printed)");
  sub->add_flag("--json", args->json,
                "machine-readable output: rows, cols, min, max, mean, filter, timings, output files");
  sub->callback([args, sub] {
    if (!sub->get_option("--png")->count()) {
      if (sub->get_option("--scale")->count()) throw descry::InvalidArgument("--scale needs --png");
      if (sub->get_option("--colormap")->count()) throw descry::InvalidArgument("--colormap needs --png");
    }
    descry::cli::run_matrix(*args);
  });
}

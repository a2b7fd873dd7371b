// SPDX-License-Identifier: MPL-2.0
// `descry retrieve SHAPES --descriptor NAME [--csv PR.csv] [--matrix D.npy] [--table T.csv]
//  [--json]`: leave-one-out retrieval over a labelled shape collection, with the Princeton Shape
// Benchmark measures (nearest neighbour, first and second tier, E-measure, DCG) and the
// interpolated precision-recall curve (Figure 5 of Mohamed & Ben Hamza), plus the class-by-class
// mean dissimilarity table (their Table 1).
//
// SHAPES is either a folder with a manifest (labels.json / shapes.json: {"shapes": [{"file": F,
// "class": C}, ...]}, or labels.csv / classes.csv with lines "file,class"), or a folder with one
// sub-folder of mesh files per class.

#include <CLI/CLI.hpp>
#include <descry/sequence/csv.hpp>
#include <descry/sequence/npy.hpp>
#include <descry/sequence/retrieval.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common.hpp"
#include "sequence_common.hpp"

namespace descry::cli {

/// Shape files and their class names.
struct LabelledShapes {
  std::vector<std::filesystem::path> files;
  std::vector<std::string> classes;  // per file
};

inline LabelledShapes read_labelled_shapes(const std::filesystem::path& root) {
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) throw IoError(root.string(), "", "not a folder");
  LabelledShapes out;
  for (const char* name : {"labels.json", "shapes.json"}) {
    const auto p = root / name;
    if (!std::filesystem::exists(p)) continue;
    std::ifstream is(p);
    json j;
    try {
      j = json::parse(is);
    } catch (const std::exception& e) {
      throw IoError(p.string(), "", std::string("invalid JSON: ") + e.what());
    }
    if (!j.is_array() && !(j.is_object() && (!j.contains("shapes") || j["shapes"].is_array())))
      throw IoError(p.string(), "", "expected a list of shapes or {\"shapes\": [...]}");
    const json& list = j.is_array() ? j : j.value("shapes", json::array());
    for (const auto& e : list) {
      if (!e.is_object() || !e.contains("file") || !e.contains("class") || !e["file"].is_string())
        throw IoError(p.string(), "", "every shape entry needs 'file' (a path) and 'class'");
      out.files.push_back(root / e["file"].get<std::string>());
      out.classes.push_back(e["class"].is_string() ? e["class"].get<std::string>() : e["class"].dump());
    }
    if (out.files.empty()) throw IoError(p.string(), "", "no shapes listed");
    return out;
  }
  for (const char* name : {"labels.csv", "classes.csv"}) {
    const auto p = root / name;
    if (!std::filesystem::exists(p)) continue;
    std::ifstream is(p);
    std::string line;
    int lineno = 0;
    while (std::getline(is, line)) {
      ++lineno;
      if (!line.empty() && line.back() == '\r') line.pop_back();
      const auto c = line.find(',');
      if (line.empty()) continue;
      if (c == std::string::npos)
        throw IoError(p.string(), "line " + std::to_string(lineno), "expected file,class");
      const std::string f = line.substr(0, c), k = line.substr(c + 1);
      if (lineno == 1 && (f == "file" || f == "path")) continue;  // header
      out.files.push_back(root / f);
      out.classes.push_back(k);
    }
    if (out.files.empty()) throw IoError(p.string(), "", "no shapes listed");
    return out;
  }
  std::vector<std::filesystem::path> dirs;
  for (const auto& e : std::filesystem::directory_iterator(root, ec))
    if (e.is_directory()) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end(), [](const auto& a, const auto& b) {
    return natural_less(a.filename().string(), b.filename().string());
  });
  for (const auto& d : dirs) {
    std::vector<std::filesystem::path> frames;
    try {
      frames = list_frames(d);
    } catch (const IoError&) {
      continue;  // a folder without meshes is not a class
    }
    for (const auto& f : frames) {
      out.files.push_back(f);
      out.classes.push_back(d.filename().string());
    }
  }
  if (out.files.empty())
    throw IoError(root.string(), "",
                  "no labels.json/labels.csv manifest and no class sub-folders of mesh files");
  return out;
}

struct RetrieveArgs {
  std::string shapes;
  DescriptorArgs d;
  std::string csv, matrix, table;
  bool json = false;
};

inline void run_retrieve(const RetrieveArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  const AnyDescriptor d = make_descriptor(args.d);
  const LabelledShapes shapes = read_labelled_shapes(args.shapes);
  std::vector<std::string> names = shapes.classes;
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  std::vector<int> labels;
  for (const auto& c : shapes.classes)
    labels.push_back(static_cast<int>(std::lower_bound(names.begin(), names.end(), c) - names.begin()));
  const Sequence all(shapes.files, std::filesystem::path(args.shapes).filename().string());
  const auto v = sequence_descriptors(d, all, args.d);
  const double t_desc = seconds_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  const Eigen::MatrixXd D = frame_matrix(d, v, nullptr, args.d, "shape pairs");
  const double t_mat = seconds_since(t1);
  if (!D.allFinite()) throw NumericalError("the dissimilarity matrix has non-finite entries");
  const RetrievalResult r = evaluate_retrieval(D, labels);
  const Eigen::MatrixXd T = class_mean_dissimilarity(D, labels);
  if (!args.csv.empty()) write_csv_columns(args.csv, {"recall", "precision"}, {r.recall, r.precision});
  if (!args.matrix.empty()) write_npy(args.matrix, D);
  if (!args.table.empty()) write_csv(args.table, T, names);
  json per_class = json::object();
  for (std::size_t c = 0; c < names.size(); ++c) {
    double nn = 0, ft = 0, st = 0, dcg = 0;
    int n = 0;
    for (std::size_t i = 0; i < labels.size(); ++i)
      if (labels[i] == static_cast<int>(c) && r.evaluated[i]) {
        nn += r.per_query[i].nn;
        ft += r.per_query[i].first_tier;
        st += r.per_query[i].second_tier;
        dcg += r.per_query[i].dcg;
        ++n;
      }
    if (n)
      per_class[names[c]] = {
          {"count", n}, {"nn", nn / n}, {"first_tier", ft / n}, {"second_tier", st / n}, {"dcg", dcg / n}};
  }
  int diagonal_smallest = 0;
  for (Eigen::Index a = 0; a < T.rows(); ++a) {
    Eigen::Index best = 0;
    for (Eigen::Index b = 1; b < T.cols(); ++b)
      if (!(T(a, b) >= T(a, best))) best = b;  // NaN-safe: a NaN never wins
    diagonal_smallest += best == a ? 1 : 0;
  }
  json j;
  j["descriptor"] = d.name();
  j["parameters"] = d.parameters();
  j["shapes"] = shapes.files.size();
  j["classes"] = names;
  j["nn"] = r.nn;
  j["first_tier"] = r.first_tier;
  j["second_tier"] = r.second_tier;
  j["e_measure"] = r.e_measure;
  j["dcg"] = r.dcg;
  j["recall"] = r.recall;
  j["precision"] = r.precision;
  j["skipped_queries"] = r.skipped_queries;
  j["per_class"] = per_class;
  json table = json::array();
  for (Eigen::Index a = 0; a < T.rows(); ++a) {
    json row = json::array();
    for (Eigen::Index b = 0; b < T.cols(); ++b)
      row.push_back(std::isfinite(T(a, b)) ? json(T(a, b)) : json());
    table.push_back(row);
  }
  j["class_table"] = table;
  j["class_table_diagonal_smallest"] = diagonal_smallest;
  j["descriptor_seconds"] = t_desc;
  j["matrix_seconds"] = t_mat;
  check_finite(j);
  if (args.json) {
    print_json(j);
    return;
  }
  std::cout << "retrieval with " << d.name() << " over " << shapes.files.size() << " shapes in "
            << names.size() << " classes: NN " << r.nn << ", first tier " << r.first_tier << ", second tier "
            << r.second_tier << ", E " << r.e_measure << ", DCG " << r.dcg
            << "\n  precision at recall 0, 0.1, .., 1:";
  for (double p : r.precision) std::cout << " " << p;
  std::cout << "\n  class table: smallest entry on the diagonal in " << diagonal_smallest << " of "
            << T.rows() << " rows\n";
}

}  // namespace descry::cli

void register_cmd_retrieve(CLI::App& app) {
  auto args = std::make_shared<descry::cli::RetrieveArgs>();
  CLI::App* sub = app.add_subcommand(
      "retrieve",
      "Leave-one-out retrieval over labelled shapes: NN, first/second tier, E, DCG, precision-recall");
  sub->add_option("shapes", args->shapes,
                  "folder: manifest labels.json/labels.csv, or one sub-folder per class")
      ->required();
  descry::cli::add_descriptor_options(sub, args->d);
  sub->add_option("--csv", args->csv, "write the precision-recall curve (recall, precision) as CSV");
  sub->add_option("--matrix", args->matrix, "write the shape-by-shape dissimilarity matrix as .npy");
  sub->add_option("--table", args->table, "write the class-by-class mean dissimilarity table as CSV");
  sub->add_flag("--json", args->json,
                "machine-readable output: nn, first_tier, second_tier, e_measure, dcg, "
                "precision, recall, per_class, class_table");
  sub->callback([args] { descry::cli::run_retrieve(*args); });
}

// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Comma-separated values: matrices (one row per line) and named columns (curves such as ROC
/// or precision-recall, with a header line), written with 17 significant digits so that doubles
/// round-trip exactly.

#include <Eigen/Core>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "descry/core/atomic_file.hpp"
#include "descry/core/error.hpp"

namespace descry {

namespace detail {
inline std::string csv_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}
}  // namespace detail

/// Writes M as CSV, row i on line i; an optional header line first; atomically
/// (core/atomic_file.hpp). \throws IoError if the file cannot be written.
inline void write_csv(const std::filesystem::path& path, const Eigen::MatrixXd& M,
                      const std::vector<std::string>& header = {}) {
  AtomicFile file(path, std::ios::out);
  std::ostream& os = file.stream();
  for (std::size_t k = 0; k < header.size(); ++k) os << (k ? "," : "") << header[k];
  if (!header.empty()) os << "\n";
  for (Eigen::Index i = 0; i < M.rows(); ++i) {
    for (Eigen::Index j = 0; j < M.cols(); ++j) os << (j ? "," : "") << detail::csv_number(M(i, j));
    os << "\n";
  }
  file.commit();
}

/// Writes named columns of equal length (e.g. {"fpr","tpr"}) with a header line.
/// \throws InvalidArgument if names and columns differ in number or the columns in length;
///         IoError if the file cannot be written.
inline void write_csv_columns(const std::filesystem::path& path, const std::vector<std::string>& names,
                              const std::vector<std::vector<double>>& columns) {
  if (names.size() != columns.size()) throw InvalidArgument("write_csv_columns: one name per column needed");
  const std::size_t n = columns.empty() ? 0 : columns[0].size();
  for (const auto& c : columns)
    if (c.size() != n) throw InvalidArgument("write_csv_columns: columns differ in length");
  Eigen::MatrixXd M(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(columns.size()));
  for (std::size_t j = 0; j < columns.size(); ++j)
    for (std::size_t i = 0; i < n; ++i)
      M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = columns[j][i];
  write_csv(path, M, names);
}

/// Reads a numeric CSV matrix. A first line that does not parse as numbers is taken as a header
/// and returned in `header` (if given).
/// \throws IoError if the file cannot be read, a cell is not a number, or rows differ in length.
inline Eigen::MatrixXd read_csv(const std::filesystem::path& path,
                                std::vector<std::string>* header = nullptr) {
  std::ifstream is(path);
  if (!is) throw IoError(path.string(), "", "cannot open for reading");
  std::vector<std::vector<double>> rows;
  std::string line;
  int lineno = 0;
  while (std::getline(is, line)) {
    ++lineno;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    std::vector<double> row;
    bool numeric = true;
    for (const auto& c : cells) {
      try {
        std::size_t used = 0;
        const double v = std::stod(c, &used);
        if (c.find_first_not_of(" \t", used) != std::string::npos) numeric = false;
        row.push_back(v);
      } catch (const std::exception&) {
        numeric = false;
      }
      if (!numeric) break;
    }
    if (!numeric) {
      if (rows.empty() && lineno == 1) {
        if (header) *header = cells;
        continue;
      }
      throw IoError(path.string(), "line " + std::to_string(lineno), "not a number");
    }
    if (!rows.empty() && row.size() != rows[0].size())
      throw IoError(path.string(), "line " + std::to_string(lineno), "row length differs from the first row");
    rows.push_back(std::move(row));
  }
  Eigen::MatrixXd M(static_cast<Eigen::Index>(rows.size()),
                    rows.empty() ? 0 : static_cast<Eigen::Index>(rows[0].size()));
  for (std::size_t i = 0; i < rows.size(); ++i)
    for (std::size_t j = 0; j < rows[i].size(); ++j)
      M(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = rows[i][j];
  return M;
}

}  // namespace descry

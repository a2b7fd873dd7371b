// SPDX-License-Identifier: MPL-2.0
#pragma once
// Shared helpers of the descry subcommands: JSON output, list parsing, the one-line error.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <descry/core/error.hpp>
#include <descry/core/types.hpp>
#include <descry/core/version.hpp>

namespace descry::cli {

using json = nlohmann::json;

/// Prints `j` on stdout, pretty enough to read, compact enough to parse line by line.
inline void print_json(const json& j) { std::cout << j.dump(2) << "\n"; }

/// Parses "1,2,3" into integers; \throws InvalidArgument naming the bad token.
template <class T>
std::vector<T> parse_list(const std::string& s, const char* what) {
  std::vector<T> out;
  std::stringstream ss(s);
  std::string tok;
  while (std::getline(ss, tok, ',')) {
    std::istringstream ts(tok);
    T v{};
    if (!(ts >> v) || !(ts >> std::ws).eof())
      throw InvalidArgument(std::string(what) + ": '" + tok + "' is not a number");
    out.push_back(v);
  }
  if (out.empty()) throw InvalidArgument(std::string(what) + ": empty list");
  return out;
}

/// Vector3-like to a JSON array.
template <class V>
json to_json_vec(const V& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace descry::cli

// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstring>
#include <descry/sequence/csv.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("csv: matrix and columns round trip exactly") {
    Eigen::MatrixXd M(3, 2);
    M << 0.1, 1.0 / 3, -7, 1e-17, 2, 3;
    const auto p = temp_file("m.csv");
    write_csv(p, M, {"a", "b"});
    std::vector<std::string> header;
    CHECK(read_csv(p, &header) == M);
    CHECK(header == std::vector<std::string>{"a", "b"});
    write_csv_columns(p, {"fpr", "tpr"}, {{0, 0.5, 1}, {0, 0.75, 1}});
    const Eigen::MatrixXd C = read_csv(p);
    CHECK(C(1, 1) == 0.75);
    CHECK_THROWS_AS(write_csv_columns(p, {"x"}, {{1}, {2}}), InvalidArgument);
  }
}

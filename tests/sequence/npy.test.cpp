// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <cstring>
#include <descry/sequence/npy.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "support/sequences.hpp"

using namespace descry;
using namespace descry::test;

TEST_SUITE("sequence") {
  TEST_CASE("npy: header bytes, alignment, C order, round trip") {
    Eigen::MatrixXd M(2, 3);
    M << 1.5, -2, 3, 4, 5e-300, 6e300;
    const std::string b = encode_npy(M);
    CHECK(b.substr(0, 8) == std::string("\x93NUMPY\x01\x00", 8));
    const std::size_t hlen = static_cast<unsigned char>(b[8]) | (static_cast<unsigned char>(b[9]) << 8);
    CHECK((10 + hlen) % 64 == 0);
    const std::string header = b.substr(10, hlen);
    CHECK(header.rfind("{'descr': '<f8', 'fortran_order': False, 'shape': (2, 3), }", 0) == 0);
    CHECK(header.back() == '\n');
    CHECK(b.size() == 10 + hlen + 6 * 8);
    // C order: the second stored double is M(0, 1) = -2.
    double second;
    std::memcpy(&second, b.data() + 10 + hlen + 8, 8);
    CHECK(second == -2.0);
    const auto path = temp_file("m.npy");
    write_npy(path, M);
    CHECK(read_npy(path) == M);
    CHECK(decode_npy(encode_npy(Eigen::MatrixXd(0, 5))).cols() == 5);
  }

  TEST_CASE("npy: reads Fortran order, float32 and 1-D, rejects garbage") {
    auto npy = [](std::string dict, const std::vector<float>& data) {
      dict.append((64 - (10 + dict.size() + 1) % 64) % 64, ' ');
      dict.push_back('\n');
      std::string b("\x93NUMPY\x01\x00", 8);
      b.push_back(static_cast<char>(dict.size()));
      b.push_back(0);
      b += dict;
      for (float v : data) b.append(reinterpret_cast<const char*>(&v), 4);
      return b;
    };
    // A Fortran-ordered float32 [[1,2],[3,4]] as numpy writes it.
    const std::string b = npy("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }", {1, 3, 2, 4});
    const Eigen::MatrixXd M = decode_npy(b);
    CHECK(M(0, 1) == 2.0);
    CHECK(M(1, 0) == 3.0);
    const Eigen::MatrixXd v =
        decode_npy(npy("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", {1, 2, 3, 4}));
    CHECK(v.rows() == 4);
    CHECK(v.cols() == 1);
    CHECK(v(3, 0) == 4.0);
    CHECK_THROWS_AS(decode_npy("not a numpy file at all"), IoError);
    CHECK_THROWS_AS(decode_npy(b.substr(0, b.size() - 3)), IoError);
    CHECK_THROWS_AS(decode_npy(npy("{'descr': '<i8', 'fortran_order': False, 'shape': (1,), }", {1, 2})),
                    IoError);
  }
}

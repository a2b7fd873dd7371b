// SPDX-License-Identifier: MPL-2.0
#include <doctest/doctest.h>

#include <descry/core/union_find.hpp>
#include <vector>

TEST_CASE("UnionFind: singletons, then unions in any order; the representative is the smallest element") {
  descry::UnionFind uf(6);
  CHECK(uf.size() == 6);
  for (descry::Index x = 0; x < 6; ++x) CHECK(uf.find(x) == x);
  uf.unite(5, 3);
  CHECK(uf.find(5) == 3);
  CHECK(uf.find(3) == 3);
  uf.unite(4, 5);  // {3, 4, 5}: root 3, although 4 and 5 were named
  CHECK(uf.find(4) == 3);
  uf.unite(1, 4);  // {1, 3, 4, 5}
  for (descry::Index x : {1, 3, 4, 5}) CHECK(uf.find(x) == 1);
  CHECK(uf.same(3, 5));
  CHECK_FALSE(uf.same(0, 1));
  CHECK_FALSE(uf.same(2, 4));
  uf.unite(1, 5);  // already one set: no change
  CHECK(uf.find(5) == 1);
  CHECK(uf.find(0) == 0);
  CHECK(uf.find(2) == 2);
}

TEST_CASE("UnionFind: a long chain is flattened by path halving and keeps its smallest element") {
  const descry::Index n = 1000;
  descry::UnionFind uf(static_cast<std::size_t>(n));
  for (descry::Index x = n - 1; x > 0; --x) uf.unite(x, x - 1);  // a path n-1 -> ... -> 0
  for (descry::Index x = 0; x < n; ++x) CHECK(uf.find(x) == 0);
  // Numbering sets by their representative gives the order of their smallest elements.
  descry::UnionFind parts(8);
  parts.unite(7, 2);
  parts.unite(6, 0);
  parts.unite(5, 7);
  std::vector<descry::Index> label(8, -1), of_root(8, -1);
  descry::Index count = 0;
  for (descry::Index v = 0; v < 8; ++v) {
    const descry::Index r = parts.find(v);
    if (of_root[r] < 0) of_root[r] = count++;
    label[v] = of_root[r];
  }
  CHECK(count == 5);
  CHECK(label == std::vector<descry::Index>{0, 1, 2, 3, 4, 2, 0, 2});
}

TEST_CASE("UnionFind: empty") {
  descry::UnionFind uf(0);
  CHECK(uf.size() == 0);
}

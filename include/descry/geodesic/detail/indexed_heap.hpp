// SPDX-License-Identifier: MPL-2.0
#pragma once

/// \file
/// Internal: a 4-ary min-heap of (key, vertex) with decrease-key through a position index, used
/// by the marching front of the geodesic backends. Keys are stored inline so comparisons never
/// chase a pointer; the storage is kept between uses so a warm heap never allocates.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "descry/core/types.hpp"

namespace descry::detail {

class IndexedQuaternaryHeap {
 public:
  struct Entry {
    double key;
    Index v;
  };

  /// Makes the heap empty and able to hold vertices [0, n).
  void reset(Index n) {
    if (pos_.size() != static_cast<std::size_t>(n))
      pos_.assign(static_cast<std::size_t>(n), -1);
    else
      for (Index i = 0; i < size_; ++i) pos_[heap_[i].v] = -1;
    if (heap_.size() < static_cast<std::size_t>(n)) heap_.resize(static_cast<std::size_t>(n));
    size_ = 0;
  }
  bool empty() const { return size_ == 0; }
  Index size() const { return size_; }
  bool contains(Index v) const { return pos_[v] >= 0; }
  const Entry& top() const { return heap_[0]; }

  /// Inserts `v` or lowers its key (a larger key is ignored).
  void push_or_decrease(Index v, double key) {
    const Index p = pos_[v];
    if (p >= 0) {
      if (!(key < heap_[p].key)) return;
      sift_up(p, Entry{key, v});
    } else {
      sift_up(size_++, Entry{key, v});
    }
  }

  Entry pop() {
    const Entry t = heap_[0];
    pos_[t.v] = -1;
    if (--size_ > 0) sift_down(heap_[size_]);
    return t;
  }

 private:
  void sift_up(Index i, Entry e) {
    while (i > 0) {
      const Index parent = (i - 1) >> 2;
      if (!(e.key < heap_[parent].key)) break;
      heap_[i] = heap_[parent];
      pos_[heap_[i].v] = i;
      i = parent;
    }
    heap_[i] = e;
    pos_[e.v] = i;
  }
  void sift_down(Entry e) {
    Index i = 0;
    for (;;) {
      const Index c = 4 * i + 1;
      if (c >= size_) break;
      Index m = c;
      const Index end = std::min<Index>(c + 4, size_);
      for (Index k = c + 1; k < end; ++k)
        if (heap_[k].key < heap_[m].key) m = k;
      if (!(heap_[m].key < e.key)) break;
      heap_[i] = heap_[m];
      pos_[heap_[i].v] = i;
      i = m;
    }
    heap_[i] = e;
    pos_[e.v] = i;
  }

  std::vector<Entry> heap_;
  std::vector<Index> pos_;
  Index size_ = 0;
};

}  // namespace descry::detail

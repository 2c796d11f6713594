#pragma once
// Disjoint sets over 0 … n-1. find() halves paths iteratively: a recursive find on a long
// chain of joins could overflow the stack.
#include <numeric>
#include <vector>

namespace coremorph::detail {

class UnionFind {
 public:
  explicit UnionFind(std::size_t n) : up_(n) { std::iota(up_.begin(), up_.end(), 0); }
  int find(int x) {
    while (up_[std::size_t(x)] != x) x = up_[std::size_t(x)] = up_[std::size_t(up_[std::size_t(x)])];
    return x;
  }
  void join(int a, int b) { up_[std::size_t(find(a))] = find(b); }

 private:
  std::vector<int> up_;
};

}  // namespace coremorph::detail

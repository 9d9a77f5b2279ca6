// Candidate robot pairs for "which pairs are closer than r?" questions asked
// every physics step (disc overlaps, minimum separations), without looking at
// all N^2 / 2 pairs each time: a Verlet list. A rebuild keeps every pair
// (i < j) whose distance is below max(reach_i, reach_j) + skin; it stays a
// superset of the pairs closer than max(reach_i, reach_j) until some robot has
// moved skin / 2 from where it was at the rebuild, which is when refresh()
// rebuilds. Exact (no pair closer than its reach is ever missed) and
// deterministic: the pairs are in lexicographic order.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

namespace mrca::world {

class PairList {
  public:
    explicit PairList(double skin_m) : skin_(skin_m) {}

    // xs, ys: positions now; reach: per robot, the distance below which its
    // pairs must be listed (may shrink between calls, never grow: a grown
    // reach needs invalidate()). Returns true when it rebuilt.
    bool refresh(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& reach);
    void invalidate() { valid_ = false; }

    const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
    std::size_t rebuilds() const { return rebuilds_; }

  private:
    void rebuild(const std::vector<double>& xs, const std::vector<double>& ys, const std::vector<double>& reach);

    double skin_;
    bool valid_ = false;
    std::vector<double> x0_, y0_;  // positions at the last rebuild
    std::vector<std::pair<int, int>> pairs_;
    std::size_t rebuilds_ = 0;
};

}  // namespace mrca::world

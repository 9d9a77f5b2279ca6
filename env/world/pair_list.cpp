#include "env/world/pair_list.hpp"

#include <algorithm>
#include <cmath>

namespace mrca::world {

bool PairList::refresh(const std::vector<double>& xs, const std::vector<double>& ys,
                       const std::vector<double>& reach) {
    if (valid_ && x0_.size() == xs.size()) {
        // A listed pair's distance changed by at most the two robots'
        // displacements: while both are under skin / 2, a pair left out (at
        // least reach + skin apart at the rebuild) is still farther than reach.
        const double limit2 = 0.25 * skin_ * skin_;
        bool moved = false;
        for (std::size_t i = 0; i < xs.size() && !moved; ++i) {
            const double dx = xs[i] - x0_[i], dy = ys[i] - y0_[i];
            moved = dx * dx + dy * dy >= limit2;
        }
        if (!moved) return false;
    }
    rebuild(xs, ys, reach);
    return true;
}

void PairList::rebuild(const std::vector<double>& xs, const std::vector<double>& ys,
                       const std::vector<double>& reach) {
    const std::size_t n = xs.size();
    x0_ = xs;
    y0_ = ys;
    pairs_.clear();
    for (std::size_t i = 0; i < n; ++i) {
        const double xi = xs[i], yi = ys[i], ri = reach[i];
        for (std::size_t j = i + 1; j < n; ++j) {
            // 1 um on top: a pair exactly at the boundary must not fall out by rounding.
            const double r = std::max(ri, reach[j]) + skin_ + 1e-6;
            const double dx = xi - xs[j], dy = yi - ys[j];
            if (dx * dx + dy * dy < r * r) pairs_.emplace_back(static_cast<int>(i), static_cast<int>(j));
        }
    }
    valid_ = true;
    ++rebuilds_;
}

}  // namespace mrca::world

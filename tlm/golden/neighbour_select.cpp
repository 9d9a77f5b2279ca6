#include "tlm/golden/neighbour_select.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace mrca::golden {

uint64_t neighbour_limit(const NeighbourSelectParams& p) {
    if (!p.limit_radius) return kNoRadiusLimit;
    // A negative radius is refused by the parameter reader; treated as 0 here.
    const int64_t r = std::max<int64_t>(0, p.radius.raw());
    return static_cast<uint64_t>(r * r);  // < 2^30
}

uint64_t squared_distance(const NeighbourPosition& a, const NeighbourPosition& b) {
    const int64_t dx = int64_t{b.x.raw()} - a.x.raw();
    const int64_t dy = int64_t{b.y.raw()} - a.y.raw();
    return static_cast<uint64_t>(dx * dx) + static_cast<uint64_t>(dy * dy);
}

NeighbourList neighbour_select(std::size_t i, const std::vector<NeighbourPosition>& robots,
                               const NeighbourSelectParams& p) {
    const uint64_t limit = neighbour_limit(p);
    struct Candidate {
        uint64_t d2;
        uint16_t id;
    };
    std::vector<Candidate> in_range;
    for (std::size_t j = 0; j < robots.size(); ++j) {
        if (j == i) continue;
        const uint64_t d2 = squared_distance(robots[i], robots[j]);
        if (d2 <= limit) in_range.push_back({d2, static_cast<uint16_t>(j)});
    }
    // A total order (distance, then id), so the list is unique.
    std::sort(in_range.begin(), in_range.end(), [](const Candidate& a, const Candidate& b) {
        return a.d2 != b.d2 ? a.d2 < b.d2 : a.id < b.id;
    });
    const std::size_t k = p.max_neighbours == 0 ? in_range.size() : std::size_t{p.max_neighbours};
    NeighbourList list;
    for (std::size_t n = 0; n < in_range.size() && n < k; ++n) list.ids.push_back(in_range[n].id);
    return list;
}

std::vector<NeighbourList> neighbour_select_all(const std::vector<NeighbourPosition>& robots,
                                                const NeighbourSelectParams& p) {
    std::vector<NeighbourList> all;
    all.reserve(robots.size());
    for (std::size_t i = 0; i < robots.size(); ++i) all.push_back(neighbour_select(i, robots, p));
    return all;
}

unsigned grid_cell_shift(const NeighbourSelectParams& p, unsigned grid_bits) {
    if (grid_bits < 1 || grid_bits > kGridBitsMax)
        throw std::invalid_argument("neighbour_select: grid_bits must be 1.." + std::to_string(kGridBitsMax));
    unsigned shift = 16;  // "no radius": the whole plane is one cell
    if (p.limit_radius) {
        const long r = std::max<long>(0, p.radius.raw());
        shift = 0;
        while ((1L << shift) < r) ++shift;  // the smallest side >= the radius (r < 2^15)
    }
    return std::max(shift, 16u - grid_bits);
}

GridCell grid_cell(const NeighbourPosition& a, unsigned shift) {
    const unsigned ux = static_cast<unsigned>(a.x.raw() + 32768), uy = static_cast<unsigned>(a.y.raw() + 32768);
    return {static_cast<uint16_t>(ux >> shift), static_cast<uint16_t>(uy >> shift)};
}

std::vector<std::size_t> grid_row_pairs(const std::vector<NeighbourPosition>& robots,
                                        const NeighbourSelectParams& p, unsigned grid_bits) {
    const unsigned shift = grid_cell_shift(p, grid_bits);
    const long side = 1L << grid_bits;
    std::vector<std::size_t> in_cell(static_cast<std::size_t>(side * side), 0);
    std::vector<GridCell> cell;
    cell.reserve(robots.size());
    for (const NeighbourPosition& r : robots) {
        cell.push_back(grid_cell(r, shift));
        ++in_cell[static_cast<std::size_t>(cell.back().cx * side + cell.back().cy)];
    }
    std::vector<std::size_t> pairs;
    pairs.reserve(robots.size());
    for (const GridCell& c : cell) {
        std::size_t sum = 0;
        for (long x = long{c.cx} - 1; x <= long{c.cx} + 1; ++x)
            for (long y = long{c.cy} - 1; y <= long{c.cy} + 1; ++y)
                if (x >= 0 && y >= 0 && x < side && y < side) sum += in_cell[static_cast<std::size_t>(x * side + y)];
        pairs.push_back(sum);
    }
    return pairs;
}

}  // namespace mrca::golden

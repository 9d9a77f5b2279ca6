// Neighbour selection (nbr): for robot i, the k nearest other robots within a
// radius, as a software planner looks only at neighbours within
// neighborDist, at most maxNeighbors (docs/golden.md "Neighbour selection").
//
//   dx = x_j - x_i, dy = y_j - y_i        (17 bits signed, exact)
//   d2 = dx^2 + dy^2                      (33 bits unsigned, Q10.22 m^2, < 2^33)
//   in range: j != i and d2 <= limit      (the boundary itself is in range)
//   limit = radius^2 (< 2^30), or 2^33 - 1 for "no radius": more than any d2
//   order: by d2, then by robot id; the first min(k, in range) are the list.
// Positions are the Q5.11 sampled positions of the robot states (metres).
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlm/fixed/formats.hpp"

namespace mrca::golden {

struct NeighbourSelectParams {
    bool limit_radius = false;      // false: "none", every other robot is in range
    fixed::Q5_11 radius{};          // Q5.11 m, >= 0; used when limit_radius
    uint16_t max_neighbours = 0;    // k; 0 = "all" (N - 1): today's behaviour
};

// The squared-distance limit of p (unsigned, Q10.22 m^2, at most 33 bits).
uint64_t neighbour_limit(const NeighbourSelectParams& p);
// Largest d2 of two Q5.11 positions is 2 * 65535^2 < 2^33; "none" is 2^33 - 1.
constexpr uint64_t kNoRadiusLimit = (uint64_t{1} << 33) - 1;

struct NeighbourPosition {
    fixed::Q5_11 x, y;  // Q5.11 m
};

// Exact squared distance of two positions (Q10.22 m^2, < 2^33).
uint64_t squared_distance(const NeighbourPosition& a, const NeighbourPosition& b);

struct NeighbourList {
    std::vector<uint16_t> ids;  // robot ids, nearest first, ties by id
    std::size_t count() const { return ids.size(); }
};

// Robot i's neighbours among `robots` (ids are indices into it, < 65536).
// k = 0 means N - 1; any k larger than the robots in range limits nothing.
NeighbourList neighbour_select(std::size_t i, const std::vector<NeighbourPosition>& robots,
                               const NeighbourSelectParams& p);
// Every robot's list, in robot order.
std::vector<NeighbourList> neighbour_select_all(const std::vector<NeighbourPosition>& robots,
                                                const NeighbourSelectParams& p);

// True when p selects every other robot for any N (the default): the
// controller then checks every other robot, exactly as without selection.
inline bool selects_all(const NeighbourSelectParams& p) { return !p.limit_radius && p.max_neighbours == 0; }

// ---- The spatial grid (the block's "grid" micro-architecture) --------------
// Not arithmetic of the list (that is neighbour_select above, whichever way it
// is computed) but which pairs the grid walks, so the timed block and the RTL
// bench share one count (docs/rtl_neighbour_select.md "The spatial grid").
// The Q5.11 plane is cut into 2^grid_bits x 2^grid_bits square cells of side
// 2^shift LSB, shift = max(ceil(log2(radius)), 16 - grid_bits) (16 for "no
// radius": one cell). A cell's side is at least the radius, so a robot in
// range of robot i sits in i's cell or one of its 8 neighbours: the grid
// walks those 3 x 3 cells and nothing else, and its list equals the
// all-pairs list.
constexpr unsigned kGridBitsMax = 6;  // 4,096 cells

// The cell side's log2 in LSB (0..16) for p and grid_bits (1..kGridBitsMax).
unsigned grid_cell_shift(const NeighbourSelectParams& p, unsigned grid_bits);

struct GridCell {
    uint16_t cx, cy;  // (x + 2^15) >> shift, (y + 2^15) >> shift: 0 .. 2^grid_bits - 1
};
GridCell grid_cell(const NeighbourPosition& a, unsigned shift);

// For every robot i, the robots (i itself included) in the 3 x 3 cells
// around i's: the pairs the grid walks for i's row.
std::vector<std::size_t> grid_row_pairs(const std::vector<NeighbourPosition>& robots,
                                        const NeighbourSelectParams& p, unsigned grid_bits);

}  // namespace mrca::golden

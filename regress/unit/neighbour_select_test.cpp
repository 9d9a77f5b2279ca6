// Neighbour selection (tlm/golden/neighbour_select): exact squared distances,
// the radius boundary, ties, k, small N; and the controller with it: with the
// defaults every command equals the one without selection.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

#include "tlm/golden/neighbour_select.hpp"
#include "tlm/golden/robot_controller.hpp"

using namespace mrca::golden;
using mrca::fixed::Q5_11;

namespace {

Q5_11 q(int v) { return Q5_11::from_raw(static_cast<int16_t>(v)); }
NeighbourPosition at(int x, int y) { return {q(x), q(y)}; }

NeighbourSelectParams params(int k, int radius = -1) {
    NeighbourSelectParams p;
    p.max_neighbours = static_cast<uint16_t>(k);
    p.limit_radius = radius >= 0;
    p.radius = q(radius < 0 ? 0 : radius);
    return p;
}

std::vector<uint16_t> ids(std::initializer_list<int> v) {
    std::vector<uint16_t> out;
    for (int x : v) out.push_back(static_cast<uint16_t>(x));
    return out;
}

// The definition, written differently: every other robot ranked by how many
// robots come before it (distance, then id).
std::vector<uint16_t> reference(std::size_t i, const std::vector<NeighbourPosition>& r, const NeighbourSelectParams& p) {
    std::vector<std::pair<uint64_t, std::size_t>> all;
    for (std::size_t j = 0; j < r.size(); ++j) {
        if (j == i) continue;
        const double dx = double(r[j].x.raw()) - r[i].x.raw(), dy = double(r[j].y.raw()) - r[i].y.raw();
        const uint64_t d2 = static_cast<uint64_t>(dx * dx + dy * dy);  // exact below 2^53
        if (p.limit_radius && d2 > static_cast<uint64_t>(p.radius.raw()) * static_cast<uint64_t>(p.radius.raw())) continue;
        all.push_back({d2, j});
    }
    std::stable_sort(all.begin(), all.end(), [](auto& a, auto& b) { return a.first < b.first; });
    std::vector<uint16_t> out;
    const std::size_t k = p.max_neighbours == 0 ? all.size() : p.max_neighbours;
    for (std::size_t n = 0; n < all.size() && n < k; ++n) out.push_back(static_cast<uint16_t>(all[n].second));
    return out;
}

}  // namespace

TEST(NeighbourSelect, SquaredDistanceIsExactAtTheInt16Extremes) {
    // dx = dy = 65535: d2 = 2 * 65535^2 = 8,589,672,450 < 2^33.
    EXPECT_EQ(squared_distance(at(-32768, -32768), at(32767, 32767)), 8589672450ull);
    EXPECT_LT(squared_distance(at(-32768, -32768), at(32767, 32767)), kNoRadiusLimit);
    EXPECT_EQ(squared_distance(at(3, 4), at(0, 0)), 25u);
    EXPECT_EQ(neighbour_limit(params(0)), (uint64_t{1} << 33) - 1);
    EXPECT_EQ(neighbour_limit(params(0, 32767)), 32767ull * 32767ull);
}

TEST(NeighbourSelect, OrdersByDistanceThenId) {
    // Robots 1 and 3 at the same distance from 0 (3-4-5 triangles), 2 nearer.
    const std::vector<NeighbourPosition> r = {at(0, 0), at(3000, 4000), at(100, 0), at(-4000, 3000), at(5000, 1)};
    EXPECT_EQ(neighbour_select(0, r, params(0)).ids, ids({2, 1, 3, 4}));
    EXPECT_EQ(neighbour_select(0, r, params(2)).ids, ids({2, 1}));
    EXPECT_EQ(neighbour_select(0, r, params(3)).ids, ids({2, 1, 3}));  // the tie goes to the lower id
    // Three robots at one place: from each, the others by id.
    const std::vector<NeighbourPosition> same = {at(7, 7), at(7, 7), at(7, 7)};
    EXPECT_EQ(neighbour_select(1, same, params(0)).ids, ids({0, 2}));
    EXPECT_EQ(neighbour_select(2, same, params(1)).ids, ids({0}));
}

TEST(NeighbourSelect, TheRadiusBoundaryIsInRange) {
    // Robot 1 exactly 1 m (2048) away, robot 2 one LSB further.
    const std::vector<NeighbourPosition> r = {at(0, 0), at(2048, 0), at(2049, 0), at(0, -2048)};
    EXPECT_EQ(neighbour_select(0, r, params(0, 2048)).ids, ids({1, 3}));
    EXPECT_EQ(neighbour_select(0, r, params(0, 2047)).ids, ids({}));
    EXPECT_EQ(neighbour_select(0, r, params(0, 2049)).ids, ids({1, 3, 2}));
    // On the boundary along a diagonal: 3-4-5 at radius 5 LSB.
    const std::vector<NeighbourPosition> d = {at(0, 0), at(3, 4), at(3, 5)};
    EXPECT_EQ(neighbour_select(0, d, params(0, 5)).ids, ids({1}));
    // Radius 0: only robots at the same place.
    const std::vector<NeighbourPosition> z = {at(9, 9), at(9, 9), at(9, 10)};
    EXPECT_EQ(neighbour_select(0, z, params(0, 0)).ids, ids({1}));
}

TEST(NeighbourSelect, KSmallerThanTheRobotsInRangeKeepsTheNearest) {
    const std::vector<NeighbourPosition> r = {at(0, 0), at(500, 0), at(400, 0), at(300, 0), at(200, 0), at(100, 0)};
    EXPECT_EQ(neighbour_select(0, r, params(1)).ids, ids({5}));
    EXPECT_EQ(neighbour_select(0, r, params(3)).ids, ids({5, 4, 3}));
    EXPECT_EQ(neighbour_select(0, r, params(3, 250)).ids, ids({5, 4}));  // radius first, then k
    EXPECT_EQ(neighbour_select(0, r, params(65535)).ids, ids({5, 4, 3, 2, 1}));  // k > N-1 limits nothing
}

TEST(NeighbourSelect, OneAndTwoRobots) {
    const std::vector<NeighbourPosition> one = {at(5, 5)};
    EXPECT_EQ(neighbour_select(0, one, params(0)).count(), 0u);
    EXPECT_EQ(neighbour_select(0, one, params(1, 0)).count(), 0u);
    const std::vector<NeighbourPosition> two = {at(0, 0), at(-32768, 32767)};
    EXPECT_EQ(neighbour_select(0, two, params(1)).ids, ids({1}));
    EXPECT_EQ(neighbour_select(1, two, params(0)).ids, ids({0}));
    EXPECT_EQ(neighbour_select(1, two, params(1, 32767)).ids, ids({}));  // 22.6 m > 16 m
    EXPECT_EQ(neighbour_select_all(two, params(0)).size(), 2u);
}

TEST(NeighbourSelect, EqualsAnIndependentReferenceOnRandomSets) {
    std::mt19937_64 rng(7);
    for (int t = 0; t < 20000; ++t) {
        const std::size_t n = 1 + rng() % 20;
        const int span = 1 << (4 + rng() % 12);  // clustered or spread, ties common when small
        std::vector<NeighbourPosition> r;
        for (std::size_t i = 0; i < n; ++i) {
            auto c = [&] { return std::clamp<int>(static_cast<int>(rng() % (2 * span + 1)) - span, -32768, 32767); };
            r.push_back(at(c(), c()));
        }
        const int k = static_cast<int>(rng() % (n + 2));
        const int radius = rng() % 3 == 0 ? -1 : static_cast<int>(rng() % (2 * span + 1)) % 32768;
        const NeighbourSelectParams p = params(k, radius);
        const std::size_t i = rng() % n;
        ASSERT_EQ(neighbour_select(i, r, p).ids, reference(i, r, p)) << "trial " << t << " n " << n << " k " << k;
    }
}

// ------------------------------------------------ the spatial grid's cells

// The side is the smallest power of two at least the radius, never finer
// than the grid covers (16 - grid_bits), and the whole plane without a radius.
TEST(NeighbourGrid, CellSideIsTheRadiusRoundedUpToAPowerOfTwoWithinTheGrid) {
    EXPECT_EQ(grid_cell_shift(params(0, 4096), 4), 12u);   // 2 m radius: 2 m cells, 16 x 16
    EXPECT_EQ(grid_cell_shift(params(0, 4097), 4), 13u);
    EXPECT_EQ(grid_cell_shift(params(0, 2048), 4), 12u);   // 1 m: the grid's 16 cells still cover the plane
    EXPECT_EQ(grid_cell_shift(params(0, 2048), 5), 11u);
    EXPECT_EQ(grid_cell_shift(params(0, 0), 6), 10u);
    EXPECT_EQ(grid_cell_shift(params(0, 32767), 6), 15u);
    EXPECT_EQ(grid_cell_shift(params(3), 4), 16u);         // no radius: one cell
    EXPECT_THROW(grid_cell_shift(params(0, 10), 0), std::invalid_argument);
    EXPECT_THROW(grid_cell_shift(params(0, 10), kGridBitsMax + 1), std::invalid_argument);
    EXPECT_EQ(grid_cell(at(-32768, 32767), 12).cx, 0u);
    EXPECT_EQ(grid_cell(at(-32768, 32767), 12).cy, 15u);
    EXPECT_EQ(grid_cell(at(0, -1), 12).cx, 8u);
    EXPECT_EQ(grid_cell(at(0, -1), 12).cy, 7u);
    EXPECT_EQ(grid_cell(at(123, -4567), 16).cx, 0u);
}

// Hand-counted rows: 2 m cells, robots in cells 8, 9, 11, 11 along x (and
// one far away in y); each row counts the robots in the 3 x 3 cells around.
TEST(NeighbourGrid, RowPairsAreTheRobotsInTheThreeByThreeCells) {
    const std::vector<NeighbourPosition> r = {at(0, 0), at(4096, 0), at(12288, 100), at(14000, -100), at(0, 30000)};
    EXPECT_EQ(grid_row_pairs(r, params(0, 4096), 4), (std::vector<std::size_t>{2, 2, 2, 2, 1}));
    // No radius: one cell, every row is every robot.
    EXPECT_EQ(grid_row_pairs(r, params(2), 4), (std::vector<std::size_t>(5, 5)));
    // Coarse grid (2 x 2 cells of 16 m): robot 4 is in cell (1, 1), the rest in (1, 0) or (1, 1).
    EXPECT_EQ(grid_row_pairs(r, params(0, 100), 1), (std::vector<std::size_t>(5, 5)));
}

// Why the grid may skip the other cells: every robot in range (the golden
// list, any k) lies in the 3 x 3 cells, on random sets of every scale.
TEST(NeighbourGrid, EveryRobotInRangeLiesInTheThreeByThreeCells) {
    std::mt19937_64 rng(23);
    std::size_t checked = 0;
    for (int t = 0; t < 20000; ++t) {
        const std::size_t n = 1 + rng() % 24;
        const int span = 1 << (4 + rng() % 12);
        std::vector<NeighbourPosition> r;
        for (std::size_t i = 0; i < n; ++i) {
            auto c = [&] { return std::clamp<int>(static_cast<int>(rng() % (2 * span + 1)) - span, -32768, 32767); };
            r.push_back(rng() % 8 == 0 ? at(static_cast<int16_t>(rng()), static_cast<int16_t>(rng())) : at(c(), c()));
        }
        const int radius = rng() % 4 == 0 ? -1 : static_cast<int>(rng() % (2 * span + 1)) % 32768;
        const NeighbourSelectParams p = params(0, radius);
        const unsigned bits = 1 + rng() % kGridBitsMax;
        const unsigned shift = grid_cell_shift(p, bits);
        const std::vector<std::size_t> pairs = grid_row_pairs(r, p, bits);
        for (std::size_t i = 0; i < n; ++i) {
            const GridCell ci = grid_cell(r[i], shift);
            ASSERT_LT(ci.cx, 1u << bits);
            ASSERT_LT(ci.cy, 1u << bits);
            std::size_t in_block = 0;
            for (std::size_t j = 0; j < n; ++j) {
                const GridCell cj = grid_cell(r[j], shift);
                in_block += std::abs(int{cj.cx} - int{ci.cx}) <= 1 && std::abs(int{cj.cy} - int{ci.cy}) <= 1;
            }
            ASSERT_EQ(pairs[i], in_block) << "trial " << t;
            for (uint16_t j : neighbour_select(i, r, p).ids) {
                const GridCell cj = grid_cell(r[j], shift);
                ASSERT_LE(std::abs(int{cj.cx} - int{ci.cx}), 1) << "trial " << t << " robot " << i << " neighbour " << j;
                ASSERT_LE(std::abs(int{cj.cy} - int{ci.cy}), 1) << "trial " << t << " robot " << i << " neighbour " << j;
                ++checked;
            }
        }
    }
    EXPECT_GT(checked, 50000u);
}

// ------------------------------------------------ the controller with selection

namespace {

std::vector<RobotState> random_step(std::mt19937_64& rng, std::size_t n) {
    const int span = 1 << (10 + rng() % 4);  // 0.5 to 4 m: crowded
    auto c = [&](int s) { return q(static_cast<int>(rng() % (2 * s + 1)) - s); };
    std::vector<RobotState> r;
    for (std::size_t i = 0; i < n; ++i)
        r.push_back({c(span), c(span), c(819), c(819), c(40), c(40), c(span), c(span),
                     static_cast<uint16_t>(rng() % 10)});
    return r;
}

void expect_same(const StepResult& a, const StepResult& b, const std::string& what) {
    ASSERT_EQ(a.commands.size(), b.commands.size()) << what;
    for (std::size_t i = 0; i < a.commands.size(); ++i) {
        const RobotCommand& x = a.commands[i];
        const RobotCommand& y = b.commands[i];
        EXPECT_EQ(x.vx.raw(), y.vx.raw()) << what << " robot " << i;
        EXPECT_EQ(x.vy.raw(), y.vy.raw()) << what << " robot " << i;
        EXPECT_EQ(x.iterations, y.iterations) << what << " robot " << i;
        EXPECT_EQ(x.free_steps, y.free_steps) << what << " robot " << i;
        EXPECT_EQ(x.reached, y.reached) << what;
        EXPECT_EQ(x.avoided, y.avoided) << what;
        EXPECT_EQ(x.fallback, y.fallback) << what;
        EXPECT_EQ(x.biased, y.biased) << what;
        EXPECT_EQ(x.overflow, y.overflow) << what;
    }
    EXPECT_EQ(a.counters.cd_ops, b.counters.cd_ops) << what;
    EXPECT_EQ(a.counters.um_ops, b.counters.um_ops) << what;
    EXPECT_EQ(a.counters.vs_ops, b.counters.vs_ops) << what;
    EXPECT_EQ(a.counters.cordic_ops, b.counters.cordic_ops) << what;
}

}  // namespace

TEST(NeighbourSelectController, DefaultsSelectEveryOtherRobot) {
    for (Policy pol : {Policy::thesis, Policy::rvo}) {
        const ControllerParams p = default_params(pol);
        EXPECT_TRUE(selects_all(p.nbr));
    }
}

// The selection path with parameters that keep every robot (k = N-1, a radius
// beyond every distance) must give exactly the commands of the path without
// selection, the defaults' path, on many random steps of both policies.
TEST(NeighbourSelectController, EveryRobotSelectedGivesTheCommandsWithoutSelection) {
    std::mt19937_64 rng(11);
    int steps = 0;
    for (Policy pol : {Policy::thesis, Policy::rvo}) {
        for (int t = 0; t < 600; ++t) {
            const std::size_t n = 1 + rng() % 10;
            const std::vector<RobotState> s = random_step(rng, n);
            const ControllerParams base = default_params(pol);
            ControllerParams all_k = base;
            all_k.nbr.max_neighbours = static_cast<uint16_t>(std::max<std::size_t>(1, n - 1));
            ControllerParams all_r = base;
            all_r.nbr.limit_radius = true;
            all_r.nbr.radius = q(32767);  // 16 m: beyond every distance of a 4 m square
            const StepResult want = accelerator_step(s, base);
            expect_same(want, accelerator_step(s, all_k), "k = N-1, step " + std::to_string(t));
            expect_same(want, accelerator_step(s, all_r), "radius 16 m, step " + std::to_string(t));
            ++steps;
        }
    }
    EXPECT_EQ(steps, 1200);
}

// With fewer neighbours the collision unit sees only them: N-1 - k fewer
// pairs per candidate, and a robot outside the radius is ignored.
TEST(NeighbourSelectController, CandidatesAreCheckedAgainstTheNeighboursOnly) {
    // Robot 0 heads for +x; robot 1 sits right in its way 0.3 m ahead, robot
    // 2 is far away. With radius 0.1 m robot 0 no longer sees robot 1.
    auto st = [](double x, double y, double tx, double ty) {
        return RobotState{q(int(x * 2048)), q(int(y * 2048)), q(0), q(0), q(0), q(0), q(int(tx * 2048)), q(int(ty * 2048)), 0};
    };
    const std::vector<RobotState> s = {st(0, 0, 3, 0), st(0.3, 0, 0.3, 0), st(-5, 5, -5, 5)};
    ControllerParams p = default_params(Policy::rvo);
    p.right_hand_rule = false;
    const StepResult all = accelerator_step(s, p);
    EXPECT_TRUE(all.commands[0].avoided);
    ControllerParams near = p;
    near.nbr.limit_radius = true;
    near.nbr.radius = q(205);  // 0.1 m
    const StepResult blind = accelerator_step(s, near);
    EXPECT_FALSE(blind.commands[0].avoided) << "robot 1 is outside the radius";
    ControllerParams k1 = p;
    k1.nbr.max_neighbours = 1;  // robot 1 is the nearest: still seen
    const StepResult one = accelerator_step(s, k1);
    EXPECT_TRUE(one.commands[0].avoided);
    EXPECT_EQ(one.commands[0].vx.raw(), all.commands[0].vx.raw());
    EXPECT_EQ(one.commands[0].vy.raw(), all.commands[0].vy.raw());
    EXPECT_LT(one.counters.cd_ops, all.counters.cd_ops);
}

// Small pieces the protocol tests share: a thread that runs a test body, and
// compute callbacks that plug the golden blocks into a TimedTarget.
#pragma once

#include <functional>
#include <random>
#include <utility>

#include <systemc>

#include "tlm/golden/collision_unit.hpp"
#include "tlm/golden/update_unit.hpp"
#include "tlm/protocol/axis_fields.hpp"
#include "tlm/protocol/timed_target.hpp"

namespace mrca::test {

// An SC_THREAD that runs `body` once from time 0.
class Runner : public sc_core::sc_module {
  public:
    Runner(const sc_core::sc_module_name& name, std::function<void()> body)
        : sc_core::sc_module(name), body_(std::move(body)) {
        SC_HAS_PROCESS(Runner);
        SC_THREAD(run);
    }

  private:
    void run() { body_(); }
    std::function<void()> body_;
};

inline protocol::TimedTarget::Compute update_unit_compute() {
    return [](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
        out = axis::pack(golden::update_unit(axis::unpack_update_unit_in(in, n)));
    };
}

inline protocol::TimedTarget::Compute collision_unit_compute(golden::Policy policy) {
    return [policy](const uint8_t* in, std::size_t n, std::vector<uint8_t>& out) {
        golden::CollisionUnitParams p;
        p.policy = policy;
        out = axis::pack(golden::collision_unit(axis::unpack_collision_unit_in(in, n), p));
    };
}

inline sc_core::sc_time ns(double v) { return sc_core::sc_time(v, sc_core::SC_NS); }

inline fixed::Q5_11 random_q(std::mt19937_64& rng) {
    return fixed::Q5_11::from_raw(static_cast<int16_t>(std::uniform_int_distribution<int>(INT16_MIN, INT16_MAX)(rng)));
}

inline golden::UpdateUnitIn random_update_in(std::mt19937_64& rng) {
    golden::UpdateUnitIn in;
    in.x = random_q(rng);
    in.y = random_q(rng);
    in.vx = random_q(rng);
    in.vy = random_q(rng);
    in.ax = random_q(rng);
    in.ay = random_q(rng);
    in.t = static_cast<uint16_t>(std::uniform_int_distribution<int>(0, 8)(rng));
    return in;
}

}  // namespace mrca::test

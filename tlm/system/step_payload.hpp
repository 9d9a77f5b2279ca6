// The accelerator's port towards the world: one transaction per control
// step. Request: every robot's state; response: every robot's command. Both
// are packed little-endian, like the units' TDATA (docs/interfaces.md):
//   state   (18 bytes): x y vx vy ax ay tx ty (int16, Q5.11) free_steps (uint16)
//   command (10 bytes): vx vy (int16, Q5.11) iterations free_steps (uint16)
//                       flags (uint8: reached, avoided, fallback, biased, overflow,
//                       made_way in bits 0..5), one reserved byte (0)
// free_steps is the robot's collision-free step counter (thesis path
// planner); it travels with the state so that a step is a pure function of
// its request, which is what lets the timed model, the golden model and the
// RTL be compared step by step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "tlm/golden/robot_controller.hpp"

namespace mrca::system {

constexpr std::size_t kStateBytes = 18;
constexpr std::size_t kCommandBytes = 10;

std::vector<uint8_t> pack_states(const std::vector<golden::RobotState>& robots);
std::vector<golden::RobotState> unpack_states(const uint8_t* data, std::size_t n);
std::vector<uint8_t> pack_commands(const std::vector<golden::RobotCommand>& commands);
std::vector<golden::RobotCommand> unpack_commands(const uint8_t* data, std::size_t n);

}  // namespace mrca::system

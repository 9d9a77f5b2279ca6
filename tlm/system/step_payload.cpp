#include "tlm/system/step_payload.hpp"

#include <stdexcept>
#include <string>

namespace mrca::system {

using fixed::Q5_11;

namespace {

void put16(std::vector<uint8_t>& b, uint16_t v) {
    b.push_back(static_cast<uint8_t>(v & 0xFF));
    b.push_back(static_cast<uint8_t>(v >> 8));
}
uint16_t get16(const uint8_t* p) { return static_cast<uint16_t>(p[0] | (p[1] << 8)); }
void putq(std::vector<uint8_t>& b, Q5_11 v) { put16(b, static_cast<uint16_t>(v.raw())); }
Q5_11 getq(const uint8_t* p) { return Q5_11::from_raw(static_cast<int16_t>(get16(p))); }

void check_size(std::size_t n, std::size_t unit, const char* what) {
    if (n % unit != 0)
        throw std::invalid_argument(std::string(what) + ": " + std::to_string(n) + " bytes is not a multiple of " +
                                    std::to_string(unit));
}

}  // namespace

std::vector<uint8_t> pack_states(const std::vector<golden::RobotState>& robots) {
    std::vector<uint8_t> b;
    b.reserve(robots.size() * kStateBytes);
    for (const golden::RobotState& r : robots) {
        for (Q5_11 v : {r.x, r.y, r.vx, r.vy, r.ax, r.ay, r.tx, r.ty}) putq(b, v);
        put16(b, r.free_steps);
    }
    return b;
}

std::vector<golden::RobotState> unpack_states(const uint8_t* data, std::size_t n) {
    check_size(n, kStateBytes, "states");
    std::vector<golden::RobotState> robots(n / kStateBytes);
    for (std::size_t i = 0; i < robots.size(); ++i) {
        const uint8_t* p = data + i * kStateBytes;
        golden::RobotState& r = robots[i];
        Q5_11* fields[] = {&r.x, &r.y, &r.vx, &r.vy, &r.ax, &r.ay, &r.tx, &r.ty};
        for (std::size_t k = 0; k < 8; ++k) *fields[k] = getq(p + 2 * k);
        r.free_steps = get16(p + 16);
    }
    return robots;
}

std::vector<uint8_t> pack_commands(const std::vector<golden::RobotCommand>& commands) {
    std::vector<uint8_t> b;
    b.reserve(commands.size() * kCommandBytes);
    for (const golden::RobotCommand& c : commands) {
        putq(b, c.vx);
        putq(b, c.vy);
        put16(b, c.iterations);
        put16(b, c.free_steps);
        b.push_back(static_cast<uint8_t>(c.reached | (c.avoided << 1) | (c.fallback << 2) | (c.biased << 3) |
                                         (c.overflow << 4) | (c.made_way << 5)));
        b.push_back(0);
    }
    return b;
}

std::vector<golden::RobotCommand> unpack_commands(const uint8_t* data, std::size_t n) {
    check_size(n, kCommandBytes, "commands");
    std::vector<golden::RobotCommand> commands(n / kCommandBytes);
    for (std::size_t i = 0; i < commands.size(); ++i) {
        const uint8_t* p = data + i * kCommandBytes;
        golden::RobotCommand& c = commands[i];
        c.vx = getq(p);
        c.vy = getq(p + 2);
        c.iterations = get16(p + 4);
        c.free_steps = get16(p + 6);
        const uint8_t f = p[8];
        c.reached = f & 1;
        c.avoided = f & 2;
        c.fallback = f & 4;
        c.biased = f & 8;
        c.overflow = f & 16;
        c.made_way = f & 32;
    }
    return commands;
}

}  // namespace mrca::system

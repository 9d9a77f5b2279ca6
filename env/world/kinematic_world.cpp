#include "env/world/kinematic_world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace mrca::world {

namespace {
// Skin of the overlap pair list: a rebuild (all pairs) every 0.2 m of travel
// of the fastest disc, about every 0.5 s at top speed.
constexpr double kOverlapSkin_m = 0.4;
}  // namespace

KinematicWorld::KinematicWorld(double step_s, const RobotModel& robot, double floor_half_m)
    : step_s_(step_s),
      robot_(robot),
      floor_half_(floor_half_m),
      footprint_(robot.footprint_m()),
      top_speed_(robot.top_speed_m_s()),
      near_(kOverlapSkin_m) {
    if (!(step_s > 0.0) || !std::isfinite(step_s))
        throw std::invalid_argument("KinematicWorld: step_s must be a positive number of seconds");
}

int KinematicWorld::add_robot(double x, double y, double heading_rad, double forward_speed_m_s) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(heading_rad) || !std::isfinite(forward_speed_m_s))
        throw std::invalid_argument("add_robot: x, y, heading and speed must be finite");
    const double speed = std::clamp(forward_speed_m_s, -top_speed_, top_speed_);
    Disc d;
    d.x = x;
    d.y = y;
    d.heading = heading_rad;
    d.vx = speed * std::cos(heading_rad);
    d.vy = speed * std::sin(heading_rad);
    discs_.push_back(d);
    near_.invalidate();
    return static_cast<int>(discs_.size()) - 1;
}

const KinematicWorld::Disc& KinematicWorld::disc(int id) const {
    if (id < 0 || id >= static_cast<int>(discs_.size()))
        throw std::out_of_range("robot " + std::to_string(id) + " does not exist (" + std::to_string(discs_.size()) +
                                " robots)");
    return discs_[static_cast<std::size_t>(id)];
}

DriveResult KinematicWorld::drive(int id, double vx, double vy) {
    disc(id);  // range check
    Disc& d = discs_[static_cast<std::size_t>(id)];
    DriveResult r;
    if (!std::isfinite(vx) || !std::isfinite(vy)) {
        d.vx = d.vy = 0.0;
        d.have_cmd = false;
        r.clipped = true;
        return r;
    }
    // The same command comes every physics step of a period: only a new
    // one costs the square root and the heading's atan2.
    if (vx == d.cmd_vx && vy == d.cmd_vy && d.have_cmd) {
        r.clipped = d.cmd_clipped;
        return r;
    }
    d.cmd_vx = vx;
    d.cmd_vy = vy;
    d.have_cmd = true;
    const double speed = std::hypot(vx, vy);
    if (speed > top_speed_) {
        // The robot's own limit: as the wheel controllers do, keep the
        // direction and drive at top speed.
        vx *= top_speed_ / speed;
        vy *= top_speed_ / speed;
        r.clipped = true;
    }
    d.cmd_clipped = r.clipped;
    d.vx = vx;
    d.vy = vy;
    // A disc has no heading of its own: report the direction it moves in
    // (kept while it stands still), so trajectories.csv reads as in ODE.
    if (speed > 1e-9) d.heading = std::atan2(vy, vx);
    return r;
}

void KinematicWorld::step() {
    for (Disc& d : discs_) {
        d.x += d.vx * step_s_;
        d.y += d.vy * step_s_;
    }
    ++steps_;
    detect_overlaps();
}

void KinematicWorld::detect_overlaps() {
    const std::size_t n = discs_.size();
    const double t = time();
    if (n >= 2) {
        xs_.resize(n);
        ys_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            xs_[i] = discs_[i].x;
            ys_[i] = discs_[i].y;
        }
        reach_.assign(n, footprint_);
        near_.refresh(xs_, ys_, reach_);
        const double f2 = footprint_ * footprint_;
        for (const auto& [a, b] : near_.pairs()) {
            const double dx = xs_[a] - xs_[b], dy = ys_[a] - ys_[b];
            const double d2 = dx * dx + dy * dy;
            if (d2 < f2) monitor_.robot_contact(a, b, footprint_ - std::sqrt(d2), t);  // depth: the overlap
        }
    }
    monitor_.end_step(t);
}

RobotPose KinematicWorld::pose(int id) const {
    const Disc& d = disc(id);
    RobotPose p;
    p.x = d.x;
    p.y = d.y;
    p.heading_rad = d.heading;
    p.vx = d.vx;
    p.vy = d.vy;
    return p;
}

bool KinematicWorld::on_floor(int id) const {
    const Disc& d = disc(id);
    return std::abs(d.x) <= floor_half_ && std::abs(d.y) <= floor_half_;
}

}  // namespace mrca::world

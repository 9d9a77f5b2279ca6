#include "env/world/world.hpp"

#include <ode/ode.h>

#include <algorithm>
#include <atomic>
#include <cstdarg>
#include <cmath>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "env/world/ode_robot.hpp"

namespace mrca::world {

using detail::GeomTag;

namespace {

std::atomic<uint64_t> g_solver_messages{0};

// ODE prints solver notes ("LCP internal error, s <= 0") on stderr, from
// which it recovers; they would clutter the command line's one-line errors,
// so they are counted instead (World::solver_messages) and not printed.
void count_message(int, const char*, va_list) { ++g_solver_messages; }

void init_ode_once() {
    // ODE's global state is initialised once per process and never closed:
    // worlds come and go (one per test), the library stays.
    static std::once_flag once;
    std::call_once(once, [] {
        dInitODE2(0);
        dSetMessageHandler(count_message);
    });
}

constexpr double kPi = 3.14159265358979323846;

double wrap(double a) {
    a = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
    return a <= -kPi ? a + 2.0 * kPi : a;
}

}  // namespace

uint64_t World::solver_messages() { return g_solver_messages.load(); }

struct World::Impl {
    WorldParams p;
    dWorldID world = nullptr;
    dSpaceID space = nullptr;  // floor plane + one sub-space per robot
    dJointGroupID contact_group = nullptr;
    GeomTag floor_tag;
    std::deque<detail::RobotTags> tags;  // deque: geoms keep pointers into it
    std::vector<detail::OdeRobot> robots;
    std::vector<TargetMarker> markers;
    ContactMonitor monitor;
    uint64_t steps = 0;
    uint64_t clips = 0;
    // ODE keeps one global random seed (dRandInt, used by some solvers). Each
    // world runs with its own copy, so another world in the process cannot
    // change this one's trajectory.
    unsigned long rand_seed = 0;
    std::vector<dContact> points;  // dCollide's output buffer, reused every call

    explicit Impl(const WorldParams& params) : p(params), monitor(params.contact_debounce_s) {}

    double now() const { return static_cast<double>(steps) * p.step_s; }

    const detail::OdeRobot& robot(int id) const {
        if (id < 0 || id >= static_cast<int>(robots.size()))
            throw std::out_of_range("robot " + std::to_string(id) + " does not exist (" +
                                    std::to_string(robots.size()) + " robots)");
        return robots[static_cast<std::size_t>(id)];
    }
    detail::OdeRobot& robot(int id) { return const_cast<detail::OdeRobot&>(std::as_const(*this).robot(id)); }

    static void near_callback(void* data, dGeomID a, dGeomID b) {
        auto* self = static_cast<Impl*>(data);
        // A robot is a sub-space: descend into it (its own geoms are never
        // collided with each other).
        if (dGeomIsSpace(a) || dGeomIsSpace(b)) {
            dSpaceCollide2(a, b, data, &near_callback);
            return;
        }
        self->collide(a, b);
    }

    void collide(dGeomID a, dGeomID b) {
        const auto* ta = static_cast<const GeomTag*>(dGeomGetData(a));
        const auto* tb = static_cast<const GeomTag*>(dGeomGetData(b));
        if (ta->robot == tb->robot) return;  // the floor with itself, or one robot's parts
        const ContactParams& c = p.contact;
        const bool floor = ta->kind == GeomTag::Kind::floor || tb->kind == GeomTag::Kind::floor;
        double mu = c.robot_mu;
        if (floor) {
            const GeomTag::Kind part = ta->kind == GeomTag::Kind::floor ? tb->kind : ta->kind;
            if (part == GeomTag::Kind::wheel) return;  // the floor touches the tread instead
            mu = part == GeomTag::Kind::tread ? c.wheel_mu : part == GeomTag::Kind::caster ? c.caster_mu : c.chassis_mu;
        } else if (ta->kind == GeomTag::Kind::tread || tb->kind == GeomTag::Kind::tread) {
            return;  // robots touch the wheel cylinder, not the floor-only tread
        }

        points.resize(static_cast<std::size_t>(std::max(1, c.max_points_per_pair)));
        const int n = dCollide(a, b, static_cast<int>(points.size()), &points[0].geom, sizeof(dContact));
        const double t = now();
        for (int i = 0; i < n; ++i) {
            dContact& k = points[static_cast<std::size_t>(i)];
            // Approx1: the friction limit is mu times the normal force, so mu
            // means what it means on paper.
            k.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
            k.surface.mu = mu;
            k.surface.soft_erp = c.soft_erp;
            k.surface.soft_cfm = c.soft_cfm;
            dJointID j = dJointCreateContact(world, contact_group, &k);
            dJointAttach(j, dGeomGetBody(a), dGeomGetBody(b));
            if (floor) monitor.floor_contact();
            else monitor.robot_contact(ta->robot, tb->robot, k.geom.depth, t);
        }
    }
};

World::World(const WorldParams& params) : impl_(std::make_unique<Impl>(params)) {
    if (!(params.step_s > 0.0) || !std::isfinite(params.step_s))
        throw std::invalid_argument("WorldParams.step_s must be a positive number of seconds");
    init_ode_once();
    Impl& w = *impl_;
    w.world = dWorldCreate();
    dWorldSetGravity(w.world, 0.0, 0.0, -params.gravity_m_s2);
    // Bodies never fall asleep: a parked robot must react to its next command.
    dWorldSetAutoDisableFlag(w.world, 0);
    w.space = dSimpleSpaceCreate(nullptr);
    w.contact_group = dJointGroupCreate(0);

    // An infinite plane: a finite floor would only let robots fall off its
    // edge. Leaving the 25 m square is reported by on_floor() instead.
    dGeomID plane = dCreatePlane(w.space, 0.0, 0.0, 1.0, 0.0);
    w.floor_tag.kind = GeomTag::Kind::floor;
    w.floor_tag.robot = -1;
    dGeomSetData(plane, &w.floor_tag);
}

World::~World() {
    Impl& w = *impl_;
    dJointGroupDestroy(w.contact_group);
    dSpaceDestroy(w.space);  // and, recursively, every robot space and geom
    dWorldDestroy(w.world);  // and every body and joint
}

int World::add_robot(double x, double y, double heading_rad, double forward_speed_m_s) {
    if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(heading_rad) || !std::isfinite(forward_speed_m_s))
        throw std::invalid_argument("add_robot: x, y, heading and speed must be finite");
    Impl& w = *impl_;
    const int id = static_cast<int>(w.robots.size());
    detail::RobotTags& t = w.tags.emplace_back();
    t.chassis = {GeomTag::Kind::chassis, id};
    t.wheel = {GeomTag::Kind::wheel, id};
    t.tread = {GeomTag::Kind::tread, id};
    t.caster = {GeomTag::Kind::caster, id};
    const double top = w.p.robot.top_speed_m_s();
    const double speed = std::clamp(forward_speed_m_s, -top, top);
    w.robots.push_back(detail::build_robot(w.world, w.space, w.p.robot, t, x, y, heading_rad, speed));
    return id;
}

int World::add_marker(double x, double y, int robot) {
    impl_->markers.push_back({robot, x, y});
    return static_cast<int>(impl_->markers.size()) - 1;
}

bool World::set_wheel_speeds(int id, double left_rad_s, double right_rad_s) {
    Impl& w = *impl_;
    detail::OdeRobot& r = w.robot(id);
    const double limit = w.p.robot.max_wheel_speed_rad_s;
    bool clipped = false;
    double want[2] = {left_rad_s, right_rad_s};
    for (int side = 0; side < 2; ++side) {
        double v = want[side];
        if (std::isnan(v)) { v = 0.0; clipped = true; }
        if (v > limit) { v = limit; clipped = true; }
        if (v < -limit) { v = -limit; clipped = true; }
        detail::set_motor(r, side, v);
    }
    if (clipped) { ++r.clips; ++w.clips; }
    return clipped;
}

void World::step() {
    Impl& w = *impl_;
    const unsigned long outside_seed = dRandGetSeed();
    dRandSetSeed(w.rand_seed);
    dSpaceCollide(w.space, &w, &Impl::near_callback);
    w.monitor.end_step(w.now());
    // The exact stepper: each robot is a tiny island (3 bodies, ~16 rows), where
    // dWorldQuickStep was measured no faster (64 robots: 0.49 ms per step
    // exact, 0.43-0.69 ms quick with 10-20 iterations) and is less exact.
    dWorldStep(w.world, w.p.step_s);
    dJointGroupEmpty(w.contact_group);
    ++w.steps;
    w.rand_seed = dRandGetSeed();
    dRandSetSeed(outside_seed);
}

void World::step_for(double seconds) {
    const auto n = static_cast<long long>(std::llround(seconds / impl_->p.step_s));
    for (long long i = 0; i < n; ++i) step();
}

RobotPose World::pose(int id) const {
    const detail::OdeRobot& r = impl_->robot(id);
    const dReal* pos = dBodyGetPosition(r.chassis);
    const dReal* rot = dBodyGetRotation(r.chassis);  // 3x4 row-major
    const dReal* vel = dBodyGetLinearVel(r.chassis);
    const dReal* ang = dBodyGetAngularVel(r.chassis);
    RobotPose p;
    p.x = pos[0];
    p.y = pos[1];
    p.heading_rad = wrap(std::atan2(rot[4], rot[0]));  // chassis +x axis = first column
    p.vx = vel[0];
    p.vy = vel[1];
    p.omega_rad_s = ang[2];
    p.tilt_rad = std::acos(std::clamp(static_cast<double>(rot[10]), -1.0, 1.0));
    return p;
}

WheelState World::wheels(int id) const {
    const detail::OdeRobot& r = impl_->robot(id);
    WheelState s;
    s.commanded_left_rad_s = r.commanded[0];
    s.commanded_right_rad_s = r.commanded[1];
    s.left_rad_s = detail::wheel_rate(r, 0);
    s.right_rad_s = detail::wheel_rate(r, 1);
    s.clip_count = r.clips;
    return s;
}

bool World::on_floor(int id) const {
    const RobotPose p = pose(id);
    const double h = impl_->p.floor_half_m;
    return std::abs(p.x) <= h && std::abs(p.y) <= h;
}

const ContactLog& World::contacts() const { return impl_->monitor.log(); }
double World::time() const { return impl_->now(); }
uint64_t World::steps() const { return impl_->steps; }
int World::robot_count() const { return static_cast<int>(impl_->robots.size()); }
uint64_t World::wheel_clip_count() const { return impl_->clips; }
const std::vector<TargetMarker>& World::markers() const { return impl_->markers; }
const WorldParams& World::params() const { return impl_->p; }

}  // namespace mrca::world

#include "env/world/ode_robot.hpp"

#include <Eigen/Dense>

namespace mrca::world::detail {

namespace {

void to_ode(const Eigen::Matrix3d& m, dMatrix3 r) {
    // dMatrix3 is 3x4 row-major (the fourth column is padding).
    for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) r[i * 4 + j] = m(i, j);
        r[i * 4 + 3] = 0.0;
    }
}

}  // namespace

OdeRobot build_robot(dWorldID world, dSpaceID parent, const RobotModel& m, RobotTags& tags,
                     double x, double y, double heading_rad, double speed_m_s) {
    OdeRobot r;
    r.space = dSimpleSpaceCreate(parent);

    // The chassis centre sits at axle height, so the pose point (axle midpoint)
    // and the chassis centre coincide.
    const Eigen::Matrix3d yaw = Eigen::AngleAxisd(heading_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Vector3d centre(x, y, m.wheel_radius_m);
    const Eigen::Vector3d forward = yaw.col(0);
    const Eigen::Vector3d lateral = yaw.col(1);  // points to the robot's left
    const Eigen::Vector3d velocity = speed_m_s * forward;

    dMass mass;
    dMatrix3 rot;
    r.chassis = dBodyCreate(world);
    dBodySetPosition(r.chassis, centre.x(), centre.y(), centre.z());
    to_ode(yaw, rot);
    dBodySetRotation(r.chassis, rot);
    dMassSetBoxTotal(&mass, m.chassis_mass_kg, m.chassis_length_m, m.chassis_width_m, m.chassis_height_m);
    dBodySetMass(r.chassis, &mass);
    dBodySetLinearVel(r.chassis, velocity.x(), velocity.y(), velocity.z());

    dGeomID box = dCreateBox(r.space, m.chassis_length_m, m.chassis_width_m, m.chassis_height_m);
    dGeomSetBody(box, r.chassis);
    dGeomSetData(box, &tags.chassis);

    // Casters are geoms of the chassis body (no joint, no mass of their own):
    // with mu = 0 a fixed sphere behaves like a ball caster and costs nothing.
    for (double side : {+1.0, -1.0}) {
        dGeomID ball = dCreateSphere(r.space, m.caster_radius_m);
        dGeomSetBody(ball, r.chassis);
        dGeomSetOffsetPosition(ball, side * m.caster_offset_m, 0.0, m.caster_radius_m - m.wheel_radius_m);
        dGeomSetData(ball, &tags.caster);
    }

    // ODE cylinders lie along their local z: turn it onto the axle (chassis y).
    Eigen::Matrix3d wheel_rot;
    wheel_rot.col(2) = lateral;
    wheel_rot.col(0) = forward;
    wheel_rot.col(1) = lateral.cross(forward);  // keeps the frame right-handed
    const double spin = speed_m_s / m.wheel_radius_m;
    for (int i = 0; i < 2; ++i) {
        const double side = i == 0 ? +1.0 : -1.0;
        const Eigen::Vector3d at = centre + side * 0.5 * m.track_m * lateral;
        dBodyID w = dBodyCreate(world);
        dBodySetPosition(w, at.x(), at.y(), at.z());
        to_ode(wheel_rot, rot);
        dBodySetRotation(w, rot);
        dMassSetCylinderTotal(&mass, m.wheel_mass_kg, 3, m.wheel_radius_m, m.wheel_width_m);
        dBodySetMass(w, &mass);
        dBodySetLinearVel(w, velocity.x(), velocity.y(), velocity.z());
        // Rolling forward (+x) is a spin about +lateral: v = w x (centre - contact).
        dBodySetAngularVel(w, spin * lateral.x(), spin * lateral.y(), spin * lateral.z());

        dGeomID g = dCreateCylinder(r.space, m.wheel_radius_m, m.wheel_width_m);
        dGeomSetBody(g, w);
        dGeomSetData(g, &tags.wheel);
        // The floor sees a sphere of the wheel's radius instead: one contact
        // point in the wheel's mid-plane, as under a narrow tyre. A cylinder
        // on a plane touches at both rims, and turning in place then scrubs
        // with the outer rims as the effective track (measured: 8% slower
        // turns than the 11.9 cm axle gives).
        dGeomID tread = dCreateSphere(r.space, m.wheel_radius_m);
        dGeomSetBody(tread, w);
        dGeomSetData(tread, &tags.tread);

        // ODE's hinge rate is axis . (w_body1 - w_body2). With the wheel as body
        // 1 and the chassis as body 2 on the +lateral axis, a positive rate is
        // the forward spin above; the other way round, positive would drive
        // backwards (docs/design.md, Toolchain).
        dJointID h = dJointCreateHinge(world, nullptr);
        dJointAttach(h, w, r.chassis);
        dJointSetHingeAnchor(h, at.x(), at.y(), at.z());
        dJointSetHingeAxis(h, lateral.x(), lateral.y(), lateral.z());
        dJointSetHingeParam(h, dParamFMax, m.max_wheel_torque_nm);
        dJointSetHingeParam(h, dParamVel, spin);

        r.wheel[i] = w;
        r.hinge[i] = h;
        r.commanded[i] = spin;
    }
    return r;
}

void set_motor(OdeRobot& robot, int side, double rad_s) {
    robot.commanded[side] = rad_s;
    dJointSetHingeParam(robot.hinge[side], dParamVel, rad_s);
}

double wheel_rate(const OdeRobot& robot, int side) { return dJointGetHingeAngleRate(robot.hinge[side]); }

}  // namespace mrca::world::detail

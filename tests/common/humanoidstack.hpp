#pragma once
// The whole-body stack the solver's tests and benchmark use on the bundled humanoid (the issue's
// 4 levels): left sole as base with the right sole's pose pinned | centre of mass x/y over the
// support | both hands' positions | rest pose. Lengths in metres, in the left sole's frame.

#include <marionette/kinematics.hpp>
#include <marionette/model.hpp>
#include <marionette/tasks.hpp>

#include <Eigen/Geometry>
#include <string>
#include <utility>

namespace marionette::test {

inline TaskStack humanoidStack(const Model& model, const Eigen::Vector3d& leftHand, const Eigen::Vector3d& rightHand,
                               const Eigen::Vector2d& com = Eigen::Vector2d(-0.0026, -0.05))
{
    const int lSole = model.findLink("l_sole");
    KinematicsData data(model);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    Task foot;
    foot.id = "right_foot";
    foot.kind = TaskKind::Pose;
    foot.level = 1;
    foot.base = lSole;
    foot.link = model.findLink("r_sole");
    const Eigen::Isometry3d pinned = data.linkInRoot[lSole].inverse() * data.linkInRoot[foot.link];
    foot.targetPosition = pinned.translation();
    foot.targetOrientation = Eigen::Quaterniond(pinned.linear());
    Task balance;
    balance.id = "com";
    balance.kind = TaskKind::CenterOfMass;
    balance.level = 2;
    balance.base = lSole;
    balance.linearAxes = AxisSelection::line(2); // x and y
    balance.targetPosition = Eigen::Vector3d(com.x(), com.y(), 0.0);
    Task left;
    left.id = "left_hand";
    left.kind = TaskKind::Position;
    left.level = 3;
    left.base = lSole;
    left.link = model.findLink("l_hand");
    left.targetPosition = leftHand;
    Task right = left;
    right.id = "right_hand";
    right.link = model.findLink("r_hand");
    right.targetPosition = rightHand;
    Task rest;
    rest.id = "rest";
    rest.kind = TaskKind::Posture;
    rest.level = 4;
    rest.restPose = Eigen::VectorXd::Zero(model.dofCount());
    rest.weight = 0.1;
    TaskStack stack;
    stack.tasks = {foot, balance, left, right, rest};
    return stack;
}

// Where a squat of depth a (hip_pitch −a, knee 2a, ankle_pitch −a) puts the hands, seen from the
// left sole.
inline std::pair<Eigen::Vector3d, Eigen::Vector3d> squatHands(const Model& model, double a)
{
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (const std::string side : {"l_", "r_"}) {
        q[model.findDof(side + "hip_pitch")] = -a;
        q[model.findDof(side + "knee")] = 2 * a;
        q[model.findDof(side + "ankle_pitch")] = -a;
    }
    KinematicsData data(model);
    forwardKinematics(model, data, q);
    const Eigen::Isometry3d sole = data.linkInRoot[model.findLink("l_sole")].inverse();
    return {sole * data.linkInRoot[model.findLink("l_hand")].translation(), sole * data.linkInRoot[model.findLink("r_hand")].translation()};
}

} // namespace marionette::test

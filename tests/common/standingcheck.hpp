#pragma once
// What a user sees of a legged robot's default setup when a hand (or the trunk) is dragged: every
// foot stays where it stood and the centre of mass stays over the support polygon. The engine, CLI
// and editor tests of the setup all check it through standingFailure.

#include <marionette/kinematics.hpp>
#include <marionette/model.hpp>
#include <marionette/setup.hpp>

#include <Eigen/Geometry>

#include <QString>

#include <vector>

namespace marionette::test {

// How far a foot may move (m) or turn (rad), and the centre of mass leave the polygon (m).
inline constexpr double standingTolerance = 1e-6;

// Empty when, from `before` to `after` (both with linkInWorld filled by placeInWorld), every
// foot's sole point moved less than 1e-6 m, every flat foot turned less than 1e-6 rad, and the
// centre of mass of `after` lies within 1e-6 m of `support` (world x/y, m); else what did not hold.
inline QString standingFailure(const Model& model, const std::vector<Foot>& feet, const std::vector<Eigen::Vector2d>& support,
                               const KinematicsData& before, const KinematicsData& after)
{
    for (const Foot& foot : feet) {
        const Eigen::Isometry3d& was = before.linkInWorld[foot.link];
        const Eigen::Isometry3d& is = after.linkInWorld[foot.link];
        const QString name = QString::fromStdString(model.links[foot.link].name);
        const double moved = (is * foot.soleInLink - was * foot.soleInLink).norm();
        if (!(moved < standingTolerance))
            return QStringLiteral("%1 moved %2 m").arg(name).arg(moved);
        const double turned = Eigen::AngleAxisd(was.linear().transpose() * is.linear()).angle();
        if (foot.flat && !(turned < standingTolerance))
            return QStringLiteral("%1 turned %2 rad").arg(name).arg(turned);
    }
    const Eigen::Vector3d com = after.linkInWorld[0] * centerOfMass(model, after, 0);
    if (!insidePolygon(support, com.head<2>(), standingTolerance))
        return QStringLiteral("centre of mass at %1 %2 m, outside the support polygon").arg(com.x()).arg(com.y());
    return {};
}

} // namespace marionette::test

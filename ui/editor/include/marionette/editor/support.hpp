#pragma once
// Balance helpers for the viewport: the support polygon of the feet that carry the robot now.

#include <Eigen/Core>
#include <vector>

namespace marionette::editor {

class Document;

// The ground outline (world frame, m, z = 0, counter-clockwise) of the project's contact
// surfaces that carry the robot: the anchor's and the pinned ones. Empty without contacts.
std::vector<Eigen::Vector3d> supportPolygon(const Document& document);

// Whether the ground projection of a world point lies inside a support polygon.
bool insideSupport(const std::vector<Eigen::Vector3d>& polygon, const Eigen::Vector3d& pointInWorld);

} // namespace marionette::editor

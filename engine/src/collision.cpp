// The self-collision model: shapes from URDF geometry, FCL objects, the pair analysis.

#include "marionette/collision.hpp"

#include "marionette/project.hpp"

#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <fcl/geometry/shape/convex.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

namespace marionette {

namespace detail {

struct FclGeometry {
    std::vector<std::shared_ptr<fcl::Convexd>> shapes; // per CollisionShape, link frame
};

} // namespace detail

struct CollisionData::Impl {
    std::vector<fcl::CollisionObjectd> objects; // per shape, placed in the root frame
};

CollisionData::CollisionData(const CollisionModel& collision) : m_impl(std::make_unique<Impl>())
{
    m_impl->objects.reserve(collision.shapes.size());
    for (const auto& shape : collision.fcl->shapes)
        m_impl->objects.emplace_back(shape);
}

CollisionData::~CollisionData() = default;

std::string_view toString(PairState state)
{
    switch (state) {
    case PairState::Enabled: return "enabled";
    case PairState::Adjacent: return "adjacent";
    case PairState::InContactAtZero: return "in_contact_at_zero";
    case PairState::AlwaysInContact: return "always_in_contact";
    case PairState::NeverInContact: return "never_in_contact";
    case PairState::Srdf: return "srdf";
    case PairState::UserDisabled: return "user_disabled";
    case PairState::UserEnabled: return "user_enabled";
    }
    return "enabled";
}

bool checked(PairState state)
{
    return state == PairState::Enabled || state == PairState::UserEnabled;
}

const CollisionPair* CollisionModel::findPair(int a, int b) const
{
    if (a > b)
        std::swap(a, b);
    for (const CollisionPair& pair : pairs)
        if (pair.first == a && pair.second == b)
            return &pair;
    return nullptr;
}

int CollisionModel::enabledPairCount() const
{
    return static_cast<int>(std::count_if(pairs.begin(), pairs.end(), [](const CollisionPair& p) { return checked(p.state); }));
}

namespace {

constexpr int cylinderSides = 32;

std::vector<Eigen::Vector3d> boxPoints(const Eigen::Vector3d& size)
{
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < 8; ++i)
        points.emplace_back((i & 1 ? 0.5 : -0.5) * size.x(), (i & 2 ? 0.5 : -0.5) * size.y(), (i & 4 ? 0.5 : -0.5) * size.z());
    return points;
}

// a prism around the cylinder: the polygon's edges touch the circle
std::vector<Eigen::Vector3d> cylinderPoints(double radius, double length)
{
    const double outer = radius / std::cos(std::numbers::pi / cylinderSides);
    std::vector<Eigen::Vector3d> points;
    for (int i = 0; i < cylinderSides; ++i) {
        const double angle = 2 * std::numbers::pi * i / cylinderSides;
        for (const double z : {-length / 2, length / 2})
            points.emplace_back(outer * std::cos(angle), outer * std::sin(angle), z);
    }
    return points;
}

// a twice-subdivided icosahedron on the unit sphere (162 points)
std::vector<Eigen::Vector3d> unitSpherePoints()
{
    const double t = (1 + std::sqrt(5.0)) / 2;
    std::vector<Eigen::Vector3d> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                                      {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
    std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                                         {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
                                         {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
    for (auto& p : v)
        p.normalize();
    for (int round = 0; round < 2; ++round) {
        std::vector<std::array<int, 3>> finer;
        auto middle = [&](int a, int b) {
            v.push_back((v[a] + v[b]).normalized()); // repeats are harmless: the hull merges them
            return static_cast<int>(v.size()) - 1;
        };
        for (const auto& [a, b, c] : f) {
            const int ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
            finer.insert(finer.end(), {{a, ab, ca}, {b, bc, ab}, {c, ca, bc}, {ab, bc, ca}});
        }
        f = std::move(finer);
    }
    return v;
}

// The smallest distance from the origin to a hull's face planes (its inscribed radius about 0).
double inradius(const ConvexPolytope& hull)
{
    double smallest = std::numeric_limits<double>::infinity();
    for (const auto& [a, b, c] : hull.triangles) {
        const Eigen::Vector3d normal = (hull.vertices[b] - hull.vertices[a]).cross(hull.vertices[c] - hull.vertices[a]).normalized();
        smallest = std::min(smallest, std::abs(normal.dot(hull.vertices[a])));
    }
    return smallest;
}

const ConvexPolytope& unitSphere()
{
    static const ConvexPolytope hull = [] {
        ConvexPolytope h = convexHullOf(unitSpherePoints()).value();
        const double scale = 1.0 / inradius(h); // circumscribe the unit sphere
        for (auto& p : h.vertices)
            p *= scale;
        return h;
    }();
    return hull;
}

std::string describe(const Geometry& geometry)
{
    switch (geometry.type) {
    case GeometryType::Box: return "box";
    case GeometryType::Cylinder: return "cylinder";
    case GeometryType::Sphere: return "sphere";
    case GeometryType::Mesh: return geometry.meshUri;
    }
    return "geometry";
}

// The polytope of one geometry in the link's frame, or an error naming why not.
Result<ConvexPolytope> polytopeOf(const Geometry& geometry, const Eigen::Isometry3d& origin, const MeshPointsReader& readMesh)
{
    ConvexPolytope hull;
    switch (geometry.type) {
    case GeometryType::Box: {
        if ((geometry.size.array() <= 0).any())
            return Error{"", "", "a box needs three positive sizes"};
        auto made = convexHullOf(boxPoints(geometry.size));
        if (!made)
            return made.error();
        hull = std::move(made.value());
        break;
    }
    case GeometryType::Cylinder: {
        if (geometry.size.x() <= 0 || geometry.size.y() <= 0)
            return Error{"", "", "a cylinder needs a positive radius and length"};
        auto made = convexHullOf(cylinderPoints(geometry.size.x(), geometry.size.y()));
        if (!made)
            return made.error();
        hull = std::move(made.value());
        break;
    }
    case GeometryType::Sphere:
        if (geometry.size.x() <= 0)
            return Error{"", "", "a sphere needs a positive radius"};
        hull = unitSphere();
        for (auto& p : hull.vertices)
            p *= geometry.size.x();
        break;
    case GeometryType::Mesh: {
        if (geometry.meshPath.empty())
            return Error{"", "", "the mesh '" + geometry.meshUri + "' does not resolve to a file"};
        if (!readMesh)
            return Error{"", "", "no mesh reader for '" + geometry.meshUri + "'"};
        auto points = readMesh(geometry.meshPath);
        if (!points)
            return points.error();
        for (auto& p : points.value())
            p = p.cwiseProduct(geometry.meshScale);
        auto made = convexHullOf(points.value());
        if (!made)
            return Error{geometry.meshPath, "", made.error().reason};
        hull = std::move(made.value());
        break;
    }
    }
    for (auto& p : hull.vertices)
        p = origin * p;
    if (origin.linear().determinant() < 0)
        for (auto& t : hull.triangles)
            std::swap(t[1], t[2]);
    return hull;
}

std::shared_ptr<fcl::Convexd> fclConvex(const ConvexPolytope& hull)
{
    auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(hull.vertices);
    auto faces = std::make_shared<std::vector<int>>();
    faces->reserve(hull.triangles.size() * 4);
    for (const auto& [a, b, c] : hull.triangles)
        faces->insert(faces->end(), {3, a, b, c});
    auto convex = std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
    convex->computeLocalAABB();
    return convex;
}

// Gap between two boxes (0 when they overlap), m.
double boxGap(const fcl::AABBd& a, const fcl::AABBd& b)
{
    const Eigen::Vector3d gap = (a.min_ - b.max_).cwiseMax(b.min_ - a.max_).cwiseMax(0.0);
    return gap.norm();
}

Eigen::VectorXd randomConfiguration(const Model& model, std::mt19937& random)
{
    Eigen::VectorXd q(model.dofCount());
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    for (int d = 0; d < model.dofCount(); ++d) {
        const Joint& joint = model.joints[model.dofJoints[d]];
        const double wide = joint.type == JointType::Prismatic ? 0.5 : std::numbers::pi;
        const double lower = std::isfinite(joint.limits.lower) ? joint.limits.lower : -wide;
        const double upper = std::isfinite(joint.limits.upper) ? joint.limits.upper : wide;
        q[d] = lower + unit(random) * (upper - lower);
    }
    return q;
}

} // namespace

Result<CollisionModel> buildCollisionModel(const Model& model, const CollisionBuildOptions& options)
{
    CollisionModel collision;
    collision.linkShapes.resize(model.links.size());
    auto fcl = std::make_shared<detail::FclGeometry>();
    // shapes: the link's collision elements, its visuals where it has none
    for (int l = 0; l < model.linkCount(); ++l) {
        const Link& link = model.links[l];
        struct Source {
            const Geometry* geometry;
            Eigen::Isometry3d origin;
            std::string name;
        };
        std::vector<Source> sources;
        for (std::size_t i = 0; i < link.collisions.size(); ++i)
            sources.push_back({&link.collisions[i].geometry, link.collisions[i].origin, "collision " + std::to_string(i)});
        if (sources.empty())
            for (std::size_t i = 0; i < link.visuals.size(); ++i)
                sources.push_back({&link.visuals[i].geometry, link.visuals[i].origin, "visual " + std::to_string(i)});
        for (const Source& source : sources) {
            const std::string name = source.name + " (" + describe(*source.geometry) + ")";
            auto hull = polytopeOf(*source.geometry, source.origin, options.readMesh);
            if (!hull) {
                collision.warnings.push_back(Warning{hull.error().file, "link '" + link.name + "', " + name, hull.error().reason + "; it is left out of the collision model"});
                continue;
            }
            collision.linkShapes[l].push_back(static_cast<int>(collision.shapes.size()));
            fcl->shapes.push_back(fclConvex(hull.value()));
            collision.shapes.push_back(CollisionShape{l, std::move(hull.value()), name});
        }
    }
    if (collision.shapes.empty())
        return Error{model.sourcePath, "", "no link has geometry a collision model can use"};
    collision.fcl = fcl;

    // every pair of links with shapes; adjacent: a link and its nearest ancestor with shapes
    std::vector<int> withShapes;
    for (int l = 0; l < model.linkCount(); ++l)
        if (!collision.linkShapes[l].empty())
            withShapes.push_back(l);
    for (std::size_t i = 0; i < withShapes.size(); ++i)
        for (std::size_t j = i + 1; j < withShapes.size(); ++j)
            collision.pairs.push_back(CollisionPair{withShapes[i], withShapes[j], PairState::Enabled});
    auto pairIndex = [&](int a, int b) {
        if (a > b)
            std::swap(a, b);
        for (std::size_t p = 0; p < collision.pairs.size(); ++p)
            if (collision.pairs[p].first == a && collision.pairs[p].second == b)
                return static_cast<int>(p);
        return -1;
    };
    for (const int l : withShapes) {
        int ancestor = model.links[l].parentLink;
        while (ancestor >= 0 && collision.linkShapes[ancestor].empty())
            ancestor = model.links[ancestor].parentLink;
        if (ancestor >= 0)
            collision.pairs[pairIndex(ancestor, l)].state = PairState::Adjacent;
    }

    // in contact at the zero pose, then always / never over random configurations
    KinematicsData data(model);
    CollisionData workspace(collision);
    forwardKinematics(model, data, Eigen::VectorXd::Zero(model.dofCount()));
    placeShapes(collision, data, workspace);
    for (CollisionPair& pair : collision.pairs)
        if (pair.state == PairState::Enabled && linksInContact(collision, workspace, pair.first, pair.second))
            pair.state = PairState::InContactAtZero;
    if (options.samples > 0) {
        std::vector<int> contacts(collision.pairs.size(), 0);
        std::mt19937 random(options.seed);
        for (int s = 0; s < options.samples; ++s) {
            forwardKinematics(model, data, randomConfiguration(model, random));
            placeShapes(collision, data, workspace);
            for (std::size_t p = 0; p < collision.pairs.size(); ++p)
                if (collision.pairs[p].state == PairState::Enabled && linksInContact(collision, workspace, collision.pairs[p].first, collision.pairs[p].second))
                    ++contacts[p];
            if (options.progress)
                options.progress(s + 1, options.samples);
        }
        for (std::size_t p = 0; p < collision.pairs.size(); ++p) {
            CollisionPair& pair = collision.pairs[p];
            if (pair.state != PairState::Enabled)
                continue;
            if (contacts[p] == 0)
                pair.state = PairState::NeverInContact;
            else if (contacts[p] >= 0.95 * options.samples)
                pair.state = PairState::AlwaysInContact;
        }
    }
    for (const auto& [a, b] : options.srdfDisabled) {
        const int p = pairIndex(model.findLink(a), model.findLink(b));
        // the SRDF's word over the sampled guesses (never, always, at zero); adjacency stays
        if (p >= 0 && collision.pairs[p].state != PairState::Adjacent)
            collision.pairs[p].state = PairState::Srdf;
    }
    return collision;
}

std::vector<Warning> applyPairChoices(const Model& model, CollisionModel& collision, const std::vector<PairChoice>& choices)
{
    std::vector<Warning> warnings;
    for (const PairChoice& choice : choices) {
        const int a = model.findLink(choice.first), b = model.findLink(choice.second);
        const std::string what = "collision pair " + choice.first + " / " + choice.second;
        if (a < 0 || b < 0) {
            warnings.push_back(Warning{"", what, "the robot has no link '" + (a < 0 ? choice.first : choice.second) + "'; the choice is ignored"});
            continue;
        }
        auto* pair = const_cast<CollisionPair*>(collision.findPair(a, b));
        if (!pair) {
            warnings.push_back(Warning{"", what, "one of the links has no collision geometry; the choice is ignored"});
            continue;
        }
        pair->state = choice.enabled ? PairState::UserEnabled : PairState::UserDisabled;
    }
    return warnings;
}

void placeShapes(const CollisionModel& collision, const KinematicsData& data, CollisionData& workspace)
{
    auto& objects = workspace.impl().objects;
    for (std::size_t s = 0; s < collision.shapes.size(); ++s) {
        const Eigen::Isometry3d& linkInRoot = data.linkInRoot[collision.shapes[s].link];
        objects[s].setTransform(linkInRoot.linear(), linkInRoot.translation());
        objects[s].computeAABB();
    }
}

bool linksInContact(const CollisionModel& collision, CollisionData& workspace, int first, int second)
{
    auto& objects = workspace.impl().objects;
    const fcl::CollisionRequestd request;
    for (const int a : collision.linkShapes[first])
        for (const int b : collision.linkShapes[second]) {
            if (!objects[a].getAABB().overlap(objects[b].getAABB()))
                continue;
            fcl::CollisionResultd result;
            if (fcl::collide(&objects[a], &objects[b], request, result) > 0)
                return true;
        }
    return false;
}

namespace {

// the nearest points of one pair's shapes whose bounding boxes come within `within` (m);
// infinite distance when none do
PairDistance nearestOfPair(const CollisionModel& collision, CollisionData& workspace, int p, double within)
{
    auto& objects = workspace.impl().objects;
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    // FCL 0.7's signed distance for convex pairs asserts in its libccd path, and its own GJK has
    // no convex-convex distance: overlapping shapes get their depth from a contact query instead
    request.enable_signed_distance = false;
    request.gjk_solver_type = fcl::GST_LIBCCD;
    const fcl::CollisionRequestd contactRequest(1, true);
    const CollisionPair& pair = collision.pairs[std::size_t(p)];
    PairDistance nearest;
    nearest.pair = p;
    nearest.distance = std::numeric_limits<double>::infinity();
    for (const int a : collision.linkShapes[pair.first])
        for (const int b : collision.linkShapes[pair.second]) {
            if (boxGap(objects[a].getAABB(), objects[b].getAABB()) > within)
                continue;
            fcl::DistanceResultd result;
            fcl::distance(&objects[a], &objects[b], request, result);
            if (result.min_distance <= 0.0) {
                // in contact: the negated penetration depth, the contact point on both
                fcl::CollisionResultd contact;
                fcl::collide(&objects[a], &objects[b], contactRequest, contact);
                result.min_distance = 0.0;
                if (contact.numContacts() > 0) {
                    const fcl::Contactd& c = contact.getContact(0);
                    result.min_distance = -c.penetration_depth;
                    result.nearest_points[0] = c.pos;
                    result.nearest_points[1] = c.pos - c.penetration_depth * c.normal;
                }
            }
            if (result.min_distance < nearest.distance) {
                nearest.distance = result.min_distance;
                nearest.pointOnFirst = result.nearest_points[0];
                nearest.pointOnSecond = result.nearest_points[1];
            }
        }
    return nearest;
}

} // namespace

void pairDistances(const CollisionModel& collision, CollisionData& workspace, double within, std::vector<PairDistance>& out)
{
    out.clear();
    for (std::size_t p = 0; p < collision.pairs.size(); ++p) {
        if (!checked(collision.pairs[p].state))
            continue;
        const PairDistance nearest = nearestOfPair(collision, workspace, int(p), within);
        if (std::isfinite(nearest.distance))
            out.push_back(nearest);
    }
}

void pairDistances(const CollisionModel& collision, CollisionData& workspace, double within, const std::vector<int>& pairs, std::vector<PairDistance>& out)
{
    out.clear();
    for (const int p : pairs)
        out.push_back(nearestOfPair(collision, workspace, p, within));
}

std::string collisionModelKey(const Project& project, const std::string& projectPath)
{
    std::string key = projectPath + '|' + project.collision.srdf;
    for (const auto& pair : project.collision.pairs)
        key += '|' + pair.first + '/' + pair.second + '=' + (pair.enabled ? '1' : '0');
    return key;
}

Result<CollisionModel> projectCollisionModel(const Project& project, const Model& model, const std::string& projectPath,
                                             const CollisionBuildOptions& options, std::vector<Warning>& warnings)
{
    CollisionBuildOptions withSrdf = options;
    if (!project.collision.srdf.empty()) {
        const std::filesystem::path srdf = std::filesystem::path(projectPath).parent_path() / project.collision.srdf;
        auto pairs = readSrdfDisabledPairs(srdf.lexically_normal().string());
        if (!pairs)
            return pairs.error();
        withSrdf.srdfDisabled.insert(withSrdf.srdfDisabled.end(), pairs->begin(), pairs->end());
    }
    auto built = buildCollisionModel(model, withSrdf);
    if (!built)
        return built.error();
    warnings.insert(warnings.end(), built->warnings.begin(), built->warnings.end());
    std::vector<PairChoice> choices;
    for (const CollisionSettings::Choice& choice : project.collision.pairs)
        choices.push_back(PairChoice{choice.first, choice.second, choice.enabled});
    for (Warning& warning : applyPairChoices(model, built.value(), choices)) {
        warning.file = projectPath;
        warnings.push_back(std::move(warning));
    }
    return built;
}

Result<std::vector<std::array<std::string, 2>>> readSrdfDisabledPairs(const std::string& path)
{
    tinyxml2::XMLDocument document;
    if (document.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS)
        return Error{path, document.ErrorLineNum() > 0 ? "line " + std::to_string(document.ErrorLineNum()) : std::string(),
                     std::string("cannot read the SRDF: ") + (document.ErrorStr() ? document.ErrorStr() : "unknown error")};
    const tinyxml2::XMLElement* robot = document.FirstChildElement("robot");
    if (!robot)
        return Error{path, "", "an SRDF has a <robot> root element"};
    std::vector<std::array<std::string, 2>> pairs;
    for (const tinyxml2::XMLElement* e = robot->FirstChildElement("disable_collisions"); e; e = e->NextSiblingElement("disable_collisions")) {
        const char* a = e->Attribute("link1");
        const char* b = e->Attribute("link2");
        if (!a || !b)
            return Error{path, "line " + std::to_string(e->GetLineNum()), "<disable_collisions> needs link1 and link2"};
        pairs.push_back({a, b});
    }
    return pairs;
}

} // namespace marionette

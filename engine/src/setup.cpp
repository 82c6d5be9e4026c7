// Automatic robot setup: classification, roles, ground, anchor, support polygon, default stack.
// Over 600 lines on purpose: these are one pass over the robot, each step reading the previous
// steps' results.
//
// The roles come from the tree at the zero pose: an "end" is the child link of a movable joint
// with no movable joint below it (a gripper's fingers do not count), its "body" the links fixed to
// it; a leg is an end whose body reaches the ground (the lowest part of the robot) and hangs from a
// trunk that no movable joint separates from the root. Names break ties (sole, foot, hand, head).

#include "marionette/setup.hpp"

#include "marionette/posing.hpp"
#include "marionette/project.hpp"
#include "marionette/srdf.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace marionette {

namespace {

std::string lowercase(std::string_view text)
{
    std::string out(text);
    std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return out;
}

bool contains(std::string_view haystack, std::string_view needle) { return lowercase(haystack).find(needle) != std::string::npos; }

// ---------------------------------------------------------------------------------------------
// geometry as points (link frame): primitives sampled, STL meshes read, other meshes through the
// options' reader (else by their origin)

std::vector<Eigen::Vector3d> readStlVertices(const std::string& path)
{
    std::vector<Eigen::Vector3d> vertices;
    std::ifstream stream(path, std::ios::binary);
    if (!stream)
        return vertices;
    std::stringstream buffer;
    buffer << stream.rdbuf();
    const std::string data = buffer.str();
    if (data.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, data.data() + 80, 4);
        if (84 + std::size_t(count) * 50 == data.size()) {
            // binary: per triangle a normal and three vertices (float32 each), then 2 bytes
            const std::size_t step = std::max<std::size_t>(1, count / 2000);
            for (std::size_t t = 0; t < count; t += step) {
                for (int v = 0; v < 3; ++v) {
                    float xyz[3];
                    std::memcpy(xyz, data.data() + 84 + t * 50 + 12 + v * 12, 12);
                    vertices.emplace_back(xyz[0], xyz[1], xyz[2]);
                }
            }
            return vertices;
        }
    }
    // ASCII: "vertex x y z" lines
    std::istringstream text(data);
    text.imbue(std::locale::classic());
    std::string word;
    while (text >> word) {
        if (word != "vertex")
            continue;
        Eigen::Vector3d v;
        if (text >> v.x() >> v.y() >> v.z())
            vertices.push_back(v);
        else
            break;
    }
    return vertices;
}

bool isStl(const std::string& path) { return lowercase(std::filesystem::path(path).extension().string()) == ".stl"; }

// A mesh file's vertices (file frame): STL read here, other formats by `readMesh`; each file once.
using MeshVertexCache = std::map<std::string, std::vector<Eigen::Vector3d>>;
const std::vector<Eigen::Vector3d>& meshVertices(const std::string& path, const SetupOptions& options, MeshVertexCache& cache)
{
    const auto found = cache.find(path);
    if (found != cache.end())
        return found->second;
    std::vector<Eigen::Vector3d> vertices;
    if (isStl(path)) {
        vertices = readStlVertices(path);
    } else if (options.readMesh) {
        // a file that cannot be read counts by its origin, as without a reader
        if (auto read = options.readMesh(path)) {
            vertices = std::move(read.value());
            // every finite vertex, at most about 6000 of them: the lowest face survives the thinning
            std::erase_if(vertices, [](const Eigen::Vector3d& v) { return !v.allFinite(); });
            if (vertices.size() > 6000) {
                const std::size_t step = vertices.size() / 6000 + 1;
                std::vector<Eigen::Vector3d> kept;
                for (std::size_t i = 0; i < vertices.size(); i += step)
                    kept.push_back(vertices[i]);
                vertices = std::move(kept);
            }
        }
    }
    return cache.emplace(path, std::move(vertices)).first->second;
}

// Points on one geometry, in the link frame; `exact` false when a mesh could not be read.
void samplePoints(const Geometry& geometry, const Eigen::Isometry3d& origin, const SetupOptions& options, MeshVertexCache& cache,
                  std::vector<Eigen::Vector3d>& out, bool& exact)
{
    constexpr int ring = 16;
    switch (geometry.type) {
    case GeometryType::Box:
        for (int corner = 0; corner < 8; ++corner) {
            const Eigen::Vector3d sign((corner & 1) ? 1 : -1, (corner & 2) ? 1 : -1, (corner & 4) ? 1 : -1);
            out.push_back(origin * (0.5 * geometry.size.cwiseProduct(sign)));
        }
        break;
    case GeometryType::Cylinder:
        for (int i = 0; i < ring; ++i) {
            const double angle = 2.0 * M_PI * i / ring;
            for (const double z : {-0.5, 0.5})
                out.push_back(origin * Eigen::Vector3d(geometry.size.x() * std::cos(angle), geometry.size.x() * std::sin(angle), z * geometry.size.y()));
        }
        break;
    case GeometryType::Sphere:
        for (int i = 0; i < ring; ++i) {
            for (int j = 0; j <= ring / 2; ++j) {
                const double azimuth = 2.0 * M_PI * i / ring;
                const double polar = M_PI * j / (ring / 2);
                out.push_back(origin * (geometry.size.x() * Eigen::Vector3d(std::sin(polar) * std::cos(azimuth), std::sin(polar) * std::sin(azimuth), std::cos(polar))));
            }
        }
        break;
    case GeometryType::Mesh:
        if (!geometry.meshPath.empty()) {
            const auto& vertices = meshVertices(geometry.meshPath, options, cache);
            for (const auto& v : vertices)
                out.push_back(origin * v.cwiseProduct(geometry.meshScale));
            if (!vertices.empty())
                break;
        }
        out.push_back(origin.translation());
        exact = false;
        break;
    }
}

// ---------------------------------------------------------------------------------------------
// the tree at the zero pose

struct End {
    int start = -1;          // child link of the last movable joint
    std::vector<int> body;   // start and the links below it (fixed, or a gripper's fingers)
    int limbBase = -1;       // where the limb branches off (or the root)
    int dofs = 0;            // movable joints between limbBase and start
    double lowest = 0.0;     // m, root frame: the lowest point of the body
    double highest = 0.0;
    bool closing = false;    // holds a closing_* frame: part of a loop, not a limb
    bool wheel = false;
};

struct Analysis {
    const Model& model;
    Eigen::VectorXd q0;
    KinematicsData data;
    std::vector<std::vector<Eigen::Vector3d>> points; // per link, link frame (collision, else visual)
    std::vector<bool> exactPoints;                    // per link: every mesh was read
    std::vector<bool> hasRoundGeometry;               // per link: a cylinder, sphere or mesh (a wheel could be one)
    double zmin = 0.0, zmax = 0.0;
    std::vector<End> ends;

    Analysis(const Model& m, const SetupOptions& options) : model(m), q0(m.clamp(Eigen::VectorXd::Zero(m.dofCount()))), data(m)
    {
        forwardKinematics(model, data, q0);
        points.resize(model.linkCount());
        exactPoints.assign(model.linkCount(), true);
        hasRoundGeometry.assign(model.linkCount(), false);
        MeshVertexCache meshCache;
        for (int l = 0; l < model.linkCount(); ++l) {
            const Link& link = model.links[l];
            bool exact = true;
            auto add = [&](const Geometry& geometry, const Eigen::Isometry3d& origin) {
                samplePoints(geometry, origin, options, meshCache, points[l], exact);
                hasRoundGeometry[l] = hasRoundGeometry[l] || geometry.type != GeometryType::Box;
            };
            if (!link.collisions.empty()) {
                for (const Collision& c : link.collisions)
                    add(c.geometry, c.origin);
            } else {
                for (const Visual& v : link.visuals)
                    add(v.geometry, v.origin);
            }
            exactPoints[l] = exact;
        }
        zmin = std::numeric_limits<double>::infinity();
        zmax = -zmin;
        for (int l = 0; l < model.linkCount(); ++l) {
            const Eigen::Isometry3d& T = data.linkInRoot[l];
            zmin = std::min(zmin, T.translation().z());
            zmax = std::max(zmax, T.translation().z());
            for (const auto& p : points[l]) {
                const double z = (T * p).z();
                zmin = std::min(zmin, z);
                zmax = std::max(zmax, z);
            }
        }
        findEnds();
    }

    double height() const { return std::max(zmax - zmin, 1e-3); }
    Eigen::Vector3d origin(int link) const { return data.linkInRoot[link].translation(); }
    bool movable(int link) const { return model.links[link].parentJoint >= 0 && model.joints[model.links[link].parentJoint].movable(); }

    // a link whose movable descendants only open and close fingers
    bool isGripper(int link) const
    {
        const Link& l = model.links[link];
        int branches = 0;
        bool onlyFingers = true;
        double reach = 0.0;
        for (int k = link + 1; k < l.subtreeEnd; ++k) {
            reach = std::max(reach, (origin(k) - origin(link)).norm());
            if (!movable(k))
                continue;
            const Joint& joint = model.joints[model.links[k].parentJoint];
            if (joint.parentLink == link)
                ++branches;
            onlyFingers = onlyFingers && (joint.type == JointType::Prismatic || joint.isMimic());
        }
        return branches >= 2 && (onlyFingers || reach < 0.1 * height()) && link != 0;
    }

    void findEnds()
    {
        // movable joints below each link, a gripper's fingers left out
        std::vector<bool> gripper(model.linkCount(), false);
        for (int l = 0; l < model.linkCount(); ++l)
            gripper[l] = isGripper(l);
        std::vector<bool> inGripper(model.linkCount(), false);
        for (int l = 0; l < model.linkCount(); ++l)
            if (gripper[l])
                for (int k = l + 1; k < model.links[l].subtreeEnd; ++k)
                    inGripper[k] = true;
        auto movableBelow = [&](int link) {
            for (int k = link + 1; k < model.links[link].subtreeEnd; ++k)
                if (movable(k) && !inGripper[k])
                    return true;
            return false;
        };
        for (int l = 1; l < model.linkCount(); ++l) {
            if (!movable(l) || inGripper[l] || movableBelow(l))
                continue;
            End end;
            end.start = l;
            for (int k = l; k < model.links[l].subtreeEnd; ++k)
                end.body.push_back(k);
            ends.push_back(std::move(end));
        }
        // limb bases: walk up until a link where two ends branch, or the root
        std::vector<int> endsBelow(model.linkCount(), 0);
        for (const End& end : ends)
            for (int l = end.start; l >= 0; l = model.links[l].parentLink)
                ++endsBelow[l];
        for (End& end : ends) {
            int link = end.start;
            while (model.links[link].parentLink >= 0 && endsBelow[link] < 2) {
                if (movable(link))
                    ++end.dofs;
                link = model.links[link].parentLink;
            }
            end.limbBase = link;
            end.lowest = std::numeric_limits<double>::infinity();
            end.highest = -end.lowest;
            for (const int k : end.body) {
                end.closing = end.closing || model.links[k].name.rfind("closing_", 0) == 0;
                for (const Eigen::Vector3d& p : worldPoints(k)) {
                    end.lowest = std::min(end.lowest, p.z());
                    end.highest = std::max(end.highest, p.z());
                }
            }
            const Joint& joint = model.joints[model.links[end.start].parentJoint];
            const Eigen::Vector3d axis = data.linkInRoot[end.start].linear() * joint.axis;
            end.wheel = joint.type == JointType::Continuous && std::abs(axis.z()) < 0.3 && hasRoundGeometry[end.start] &&
                        end.lowest < zmin + 0.05 * height();
        }
    }

    // the link's sample points and its origin, in the root frame
    std::vector<Eigen::Vector3d> worldPoints(int link) const
    {
        std::vector<Eigen::Vector3d> out{origin(link)};
        for (const auto& p : points[link])
            out.push_back(data.linkInRoot[link] * p);
        return out;
    }
};

// The body link whose name holds the first of `words` found, else `fallback`.
int pickByName(const Model& model, const std::vector<int>& body, std::initializer_list<const char*> words, int fallback)
{
    for (const char* word : words)
        for (const int link : body)
            if (contains(model.links[link].name, word))
                return link;
    return fallback;
}

// The body link farthest from the end's start (a tool tip).
int farthest(const Analysis& a, const End& end)
{
    int best = end.start;
    double distance = -1.0;
    for (const int link : end.body) {
        const double d = (a.origin(link) - a.origin(end.start)).norm();
        if (d > distance + 1e-9) {
            distance = d;
            best = link;
        }
    }
    return best;
}

std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points)
{
    std::sort(points.begin(), points.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
    points.erase(std::unique(points.begin(), points.end(), [](const auto& a, const auto& b) { return (a - b).norm() < 1e-9; }), points.end());
    if (points.size() < 3)
        return points;
    auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
    };
    // Andrew's monotone chain, counter-clockwise
    std::vector<Eigen::Vector2d> hull(2 * points.size());
    std::size_t k = 0;
    for (const auto& p : points) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], p) <= 1e-12)
            --k;
        hull[k++] = p;
    }
    for (std::size_t i = points.size() - 1, t = k + 1; i-- > 0;) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], points[i]) <= 1e-12)
            --k;
        hull[k++] = points[i];
    }
    hull.resize(k - 1);
    return hull;
}

// How firmly the rest pose holds each joint, so that the body moves as an animator expects when a
// hand or the head is dragged: the nearer chain first. A joint d movable joints away from the
// nearest hand, tool or head weighs 2^d / 16, at least 1/16 and at most 1: on the bundled humanoid
// the elbow 1/16, the shoulder 1/8 and 1/4, the hip yaw 1/4 (the trunk is two joints below the
// head), the rest of the legs 1/2 and 1, so that a hand drag bends the arm before it turns the
// trunk, and the legs last. Empty (all 1) when the robot has no such links.
Eigen::VectorXd nearerChainFirst(const Model& model, const RobotRoles& roles)
{
    std::vector<int> effectors = roles.tools;
    if (roles.head >= 0)
        effectors.push_back(roles.head);
    if (effectors.empty() || model.dofCount() == 0)
        return {};
    // links' distances in movable joints from the nearest effector (fixed joints cost nothing);
    // the tree is small and its edges cost 0 or 1: relax until nothing changes
    const int unreached = std::numeric_limits<int>::max() / 2;
    std::vector<int> distance(model.linkCount(), unreached);
    for (const int link : effectors)
        distance[link] = 0;
    for (bool changed = true; changed;) {
        changed = false;
        for (const Joint& joint : model.joints) {
            if (joint.parentLink < 0 || joint.childLink < 0)
                continue;
            const int cost = joint.movable() ? 1 : 0;
            int& a = distance[joint.parentLink];
            int& b = distance[joint.childLink];
            if (b + cost < a) {
                a = b + cost;
                changed = true;
            }
            if (a + cost < b) {
                b = a + cost;
                changed = true;
            }
        }
    }
    Eigen::VectorXd weights = Eigen::VectorXd::Ones(model.dofCount());
    for (int dof = 0; dof < model.dofCount(); ++dof) {
        const Joint& joint = model.joints[model.dofJoints[dof]];
        const int d = std::min(distance[joint.parentLink], distance[joint.childLink]);
        weights[dof] = d >= unreached ? 1.0 : std::min(1.0, std::ldexp(1.0, d) / 16.0);
    }
    return weights;
}

// The pose the setup starts from when no named pose is given: the zero pose, clamped into the
// limits, with the joints of the hands', tools' and head's chains moved kReadyMargin (at most a
// tenth of their range) off any limit they sit on or near. A chain resting on a limit cannot move
// towards it, and a drag of its hand then reaches through the legs and trunk instead: on Wolfgang
// both shoulder rolls rest on a limit at the zero pose, and a hand drag of a few centimetres from
// there folded the hips to 99° where from a shoulder roll 0.15 rad off its limit it moved them
// under 2°. The legs and the trunk below the arms stay as they are: the feet are pinned from this
// pose, and the stance is the robot's own.
constexpr double kReadyMargin = 0.15; // rad (or m for a prismatic joint, at most a tenth of its range)

Eigen::VectorXd readyPose(const Model& model, const RobotRoles& roles, Eigen::VectorXd q)
{
    // links that carry a foot: the joints above them move the stance, not a hand
    std::vector<bool> carriesFoot(model.linkCount(), false);
    for (const Foot& foot : roles.feet)
        for (int link = foot.link; link >= 0 && !carriesFoot[link]; link = model.links[link].parentLink)
            carriesFoot[link] = true;
    std::vector<int> effectors = roles.tools;
    if (roles.head >= 0)
        effectors.push_back(roles.head);
    const Eigen::VectorXd lower = model.lowerLimits(), upper = model.upperLimits();
    for (const int effector : effectors) {
        for (int link = effector; link >= 0 && !carriesFoot[link] && model.links[link].parentJoint >= 0; link = model.links[link].parentLink) {
            const Joint& joint = model.joints[model.links[link].parentJoint];
            if (!joint.movable() || joint.isMimic() || joint.dof < 0)
                continue;
            const int dof = joint.dof;
            const double range = upper[dof] - lower[dof];
            if (!(range > 0.0))
                continue; // a joint with no room
            const double margin = std::isfinite(range) ? std::min(kReadyMargin, 0.1 * range) : kReadyMargin;
            if (std::isfinite(lower[dof]))
                q[dof] = std::max(q[dof], lower[dof] + margin);
            if (std::isfinite(upper[dof]))
                q[dof] = std::min(q[dof], upper[dof] - margin);
        }
    }
    return q;
}

// Area centroid of a convex polygon; the mean of its points when it has no area.
Eigen::Vector2d centroid(const std::vector<Eigen::Vector2d>& polygon)
{
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : polygon)
        mean += p;
    mean /= std::max<std::size_t>(1, polygon.size());
    if (polygon.size() < 3)
        return mean;
    double area = 0.0;
    Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const auto& a = polygon[i];
        const auto& b = polygon[(i + 1) % polygon.size()];
        const double cross = a.x() * b.y() - b.x() * a.y();
        area += cross;
        weighted += cross * (a + b);
    }
    return std::abs(area) < 1e-12 ? mean : Eigen::Vector2d(weighted / (3.0 * area));
}

// Where the balance holds the centre of mass (world x/y, m): where it is at the rest pose when that
// lies in the inner half of the support polygon (the polygon shrunk by half about its centroid),
// else the point of that inner half nearest it on the way to the centroid. A robot that stands
// well at rest keeps its stance, and the first drag does not start by moving its whole body
// (Wolfgang's centre of mass rests 3 cm behind the middle of its long feet: moving it there
// leaned the robot and bent both arms 25° to hold the hands); one that rests near an edge is
// brought inwards.
Eigen::Vector2d balancePoint(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& com)
{
    const Eigen::Vector2d middle = centroid(polygon);
    std::vector<Eigen::Vector2d> inner;
    for (const Eigen::Vector2d& p : polygon)
        inner.push_back(middle + 0.5 * (p - middle));
    if (polygon.size() < 3 || insidePolygon(inner, com))
        return polygon.size() < 3 ? middle : com;
    // the farthest point towards the centre of mass still inside (bisection: the set is convex)
    double in = 0.0, out = 1.0;
    for (int i = 0; i < 40; ++i) {
        const double t = 0.5 * (in + out);
        (insidePolygon(inner, middle + t * (com - middle)) ? in : out) = t;
    }
    return middle + in * (com - middle);
}

Foot makeFoot(const Analysis& a, const End& end)
{
    const Model& model = a.model;
    Foot foot;
    foot.link = pickByName(model, end.body, {"sole", "foot"}, -1);
    const bool soleFrame = foot.link >= 0 && contains(model.links[foot.link].name, "sole");
    std::vector<Eigen::Vector3d> bodyPoints;
    for (const int link : end.body) {
        const auto points = a.worldPoints(link);
        if (!a.points[link].empty())
            bodyPoints.insert(bodyPoints.end(), points.begin() + 1, points.end());
    }
    if (bodyPoints.empty())
        bodyPoints.push_back(a.origin(end.start));
    double lowest = std::numeric_limits<double>::infinity();
    for (const auto& p : bodyPoints)
        lowest = std::min(lowest, p.z());
    if (foot.link < 0) {
        // no name helps: the body link nearest to the lowest point
        double best = std::numeric_limits<double>::infinity();
        for (const int link : end.body) {
            const double d = std::abs(a.origin(link).z() - lowest);
            if (d < best - 1e-9) {
                best = d;
                foot.link = link;
            }
        }
    }
    const Eigen::Isometry3d& linkInRoot = a.data.linkInRoot[foot.link];
    if (soleFrame) {
        // a sole frame's xy plane is the ground: the contact is what lies within 5 mm of it
        const Eigen::Isometry3d rootInSole = linkInRoot.inverse();
        std::vector<Eigen::Vector2d> contact;
        double bottom = 0.0;
        for (const auto& p : bodyPoints)
            bottom = std::min(bottom, (rootInSole * p).z());
        for (const auto& p : bodyPoints) {
            const Eigen::Vector3d q = rootInSole * p;
            if (q.z() <= bottom + 0.005)
                contact.emplace_back(q.x(), q.y());
        }
        contact.emplace_back(0.0, 0.0);
        for (const auto& p : convexHull(contact))
            foot.contactInLink.emplace_back(p.x(), p.y(), 0.0);
        return foot;
    }
    // the contact: the points within 5 mm of the lowest one
    const double ground = lowest;
    std::vector<Eigen::Vector2d> contact;
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : bodyPoints) {
        if (p.z() <= ground + 0.005) {
            contact.emplace_back(p.x(), p.y());
            mean += contact.back();
        }
    }
    if (contact.empty())
        contact.emplace_back(linkInRoot.translation().x(), linkInRoot.translation().y());
    else
        mean /= double(contact.size());
    contact = convexHull(contact);
    double extent = 0.0;
    for (const auto& p : contact)
        for (const auto& q : contact)
            extent = std::max(extent, (p - q).norm());
    foot.flat = extent >= 0.04; // a ball or a tip is a point foot
    const Eigen::Isometry3d rootInLink = linkInRoot.inverse();
    foot.soleInLink = rootInLink * Eigen::Vector3d(mean.x(), mean.y(), ground);
    const double soleZ = (linkInRoot * foot.soleInLink).z();
    for (const auto& p : contact)
        foot.contactInLink.push_back(rootInLink * Eigen::Vector3d(p.x(), p.y(), soleZ));
    return foot;
}

Eigen::Vector3d soleInRoot(const Analysis& a, const Foot& foot) { return a.data.linkInRoot[foot.link] * foot.soleInLink; }

// The hand's link in an end: named like a hand, else its tip.
int handLink(const Analysis& a, const End& end)
{
    return pickByName(a.model, end.body, {"hand", "wrist", "palm", "gripper", "tcp", "tool", "ee"}, farthest(a, end));
}

int toolLink(const Analysis& a, const End& end)
{
    return pickByName(a.model, end.body, {"tool0", "tcp", "tool", "ee_link", "flange", "hand", "gripper", "ee", "wrist"}, farthest(a, end));
}

std::string name(const Model& model, int link) { return link >= 0 ? model.links[link].name : std::string("(none)"); }

// +1 when a link's name says left (l_, _l, left, Left, L before a capital), −1 right, 0 neither;
// only names the mirror map pairs with another name count
int sideByName(std::string_view text)
{
    const std::string n(text);
    if (mirroredName(n) == n)
        return 0;
    const std::string lower = lowercase(n);
    auto starts = [&](const char* prefix) { return lower.rfind(prefix, 0) == 0; };
    auto ends = [&](const char* suffix) { return lower.size() >= 2 && lower.compare(lower.size() - 2, 2, suffix) == 0; };
    if (lower.find("left") != std::string::npos || starts("l_") || ends("_l") || (n.size() > 1 && n[0] == 'L' && std::isupper(static_cast<unsigned char>(n[1]))))
        return 1;
    if (lower.find("right") != std::string::npos || starts("r_") || ends("_r") || (n.size() > 1 && n[0] == 'R' && std::isupper(static_cast<unsigned char>(n[1]))))
        return -1;
    return 0;
}

// Which of two links is on the left: by their names when those name opposite sides (robots whose
// root frame does not face +x, as iCub's), else by the side of the body (+y is left).
bool firstIsLeft(const Analysis& a, int first, int second, const Eigen::Vector3d& firstAt, const Eigen::Vector3d& secondAt)
{
    const int byName = sideByName(a.model.links[first].name) - sideByName(a.model.links[second].name);
    if (byName != 0)
        return byName > 0;
    return firstAt.y() >= secondAt.y();
}

} // namespace

Foot footOfLink(const Model& model, int link, const SetupOptions& options)
{
    const Analysis a(model, options);
    // the rigid body of the link: up to the child of its last movable joint, then everything fixed below
    int start = link;
    while (start > 0 && !a.movable(start))
        start = model.links[start].parentLink;
    End end;
    end.start = start;
    std::vector<int> stack{start};
    while (!stack.empty()) {
        const int current = stack.back();
        stack.pop_back();
        end.body.push_back(current);
        for (const int joint : model.links[current].childJoints)
            if (!model.joints[joint].movable())
                stack.push_back(model.joints[joint].childLink);
    }
    std::sort(end.body.begin(), end.body.end());
    // the chosen link first, so that a name match elsewhere in the body does not replace it
    end.body.erase(std::remove(end.body.begin(), end.body.end(), link), end.body.end());
    end.body.insert(end.body.begin(), link);
    Foot foot = makeFoot(a, end);
    if (foot.link != link) {
        // the link itself is the sole frame when named otherwise: move the sole into its frame
        const Eigen::Isometry3d otherInLink = a.data.linkInRoot[link].inverse() * a.data.linkInRoot[foot.link];
        foot.soleInLink = otherInLink * foot.soleInLink;
        for (auto& corner : foot.contactInLink)
            corner = otherInLink * corner;
        foot.link = link;
    }
    return foot;
}

std::string_view toString(RobotKind kind)
{
    switch (kind) {
    case RobotKind::Humanoid: return "humanoid";
    case RobotKind::Quadruped: return "quadruped";
    case RobotKind::MultiLegged: return "multi_legged";
    case RobotKind::Wheeled: return "wheeled";
    case RobotKind::Arm: return "arm";
    case RobotKind::Other: return "other";
    }
    return "other";
}

bool robotKindFromString(std::string_view text, RobotKind& kind)
{
    for (const RobotKind k : {RobotKind::Humanoid, RobotKind::Quadruped, RobotKind::MultiLegged, RobotKind::Wheeled, RobotKind::Arm, RobotKind::Other})
        if (toString(k) == text) {
            kind = k;
            return true;
        }
    return false;
}

RobotRoles detectRoles(const Model& model, const SetupOptions& options)
{
    RobotRoles roles;
    if (model.dofCount() == 0) {
        roles.notes.push_back("no movable joint: nothing to pose");
        return roles;
    }
    const Analysis a(model, options);
    const double height = a.height();

    // legs reach the ground and hang from a trunk that is rigidly the root's
    std::vector<const End*> legs, wheels, others;
    for (const End& end : a.ends) {
        if (end.closing)
            continue;
        if (end.wheel)
            wheels.push_back(&end);
        else if (end.lowest <= a.zmin + 0.08 * height && end.dofs >= 2 && end.lowest < a.origin(end.limbBase).z() - 0.2 * height)
            legs.push_back(&end);
        else
            others.push_back(&end);
    }
    int trunk = -1;
    if (legs.size() >= 2) {
        trunk = legs.front()->start;
        for (const End* leg : legs)
            trunk = model.commonAncestor(trunk, leg->start);
        for (int l = trunk; l > 0; l = model.links[l].parentLink)
            if (a.movable(l))
                trunk = -1; // a movable joint between the root and the legs: an arm pointing down, not a leg
        if (trunk < 0) {
            others.insert(others.end(), legs.begin(), legs.end());
            legs.clear();
        }
    } else {
        others.insert(others.end(), legs.begin(), legs.end());
        legs.clear();
    }
    std::sort(others.begin(), others.end(), [](const End* x, const End* y) { return x->start < y->start; });

    if (legs.size() >= 2) {
        roles.kind = legs.size() == 2 ? RobotKind::Humanoid : legs.size() == 4 ? RobotKind::Quadruped : RobotKind::MultiLegged;
        roles.trunk = trunk;
        roles.base = trunk;
        for (const End* leg : legs)
            roles.feet.push_back(makeFoot(a, *leg));
        roles.notes.push_back(std::to_string(legs.size()) + " legs reach the ground below '" + name(model, trunk) + "'");
        if (roles.kind == RobotKind::Humanoid) {
            const bool firstLeft = firstIsLeft(a, roles.feet[0].link, roles.feet[1].link, soleInRoot(a, roles.feet[0]), soleInRoot(a, roles.feet[1]));
            roles.leftFoot = firstLeft ? 0 : 1;
            roles.rightFoot = firstLeft ? 1 : 0;
            roles.anchorFoot = roles.leftFoot;
        }
    } else if (wheels.size() >= 2) {
        roles.kind = RobotKind::Wheeled;
        for (const End* wheel : wheels)
            roles.wheels.push_back(wheel->start);
        roles.notes.push_back(std::to_string(wheels.size()) + " wheels on the ground");
    } else if (!others.empty()) {
        roles.kind = RobotKind::Arm;
        roles.notes.push_back("a fixed base with " + std::to_string(others.size()) + (others.size() == 1 ? " tool" : " tools"));
    } else {
        roles.notes.push_back("no limb found");
    }

    // head: named so, or (three or more upper ends) the most central one above the others
    const End* head = nullptr;
    if (roles.kind == RobotKind::Humanoid || roles.kind == RobotKind::Quadruped || roles.kind == RobotKind::MultiLegged) {
        for (const End* end : others)
            if (pickByName(model, end->body, {"head"}, -1) >= 0)
                head = end;
        if (!head && others.size() >= 3 && roles.kind == RobotKind::Humanoid) {
            const End* central = others.front();
            for (const End* end : others)
                if (std::abs(a.origin(end->start).y()) < std::abs(a.origin(central->start).y()))
                    central = end;
            bool highest = true;
            for (const End* end : others)
                highest = highest && (end == central || end->highest < central->highest);
            if (highest)
                head = central;
        }
        if (head) {
            roles.head = pickByName(model, head->body, {"head", "camera", "neck"}, head->start);
            roles.notes.push_back("head: '" + name(model, roles.head) + "'");
        }
    }
    // hands and tools: every other end; a left/right pair by side, checked against the names
    std::vector<const End*> tools;
    for (const End* end : others)
        if (end != head)
            tools.push_back(end);
    const bool legged = !roles.feet.empty();
    for (const End* end : tools)
        roles.tools.push_back(legged ? handLink(a, *end) : toolLink(a, *end));
    if (roles.tools.size() >= 2) {
        // the outermost pair on either side of the body, or the pair the names call left and right
        int left = roles.tools.front(), right = roles.tools.front();
        for (const int tool : roles.tools) {
            if (a.origin(tool).y() > a.origin(left).y())
                left = tool;
            if (a.origin(tool).y() < a.origin(right).y())
                right = tool;
        }
        bool paired = a.origin(left).y() - a.origin(right).y() > 0.01 && a.origin(left).y() > -1e-6 && a.origin(right).y() < 1e-6;
        for (const int tool : roles.tools)
            for (const int other : roles.tools)
                if (tool != other && sideByName(model.links[tool].name) == 1 && mirroredName(model.links[tool].name) == model.links[other].name) {
                    left = tool;
                    right = other;
                    paired = true;
                }
        if (paired && !firstIsLeft(a, left, right, a.origin(left), a.origin(right)))
            std::swap(left, right);
        if (paired) {
            roles.leftHand = left;
            roles.rightHand = right;
            const bool named = mirroredName(model.links[left].name) == model.links[right].name;
            roles.notes.push_back("hands: '" + name(model, left) + "' (left) and '" + name(model, right) + "' (right), " +
                                  (named ? "paired by name and side" : "by side"));
        }
    }
    return roles;
}

RobotSetup buildSetup(const Model& model, const RobotRoles& roles, const Eigen::VectorXd& restPose, const SetupOptions& options)
{
    RobotSetup setup;
    setup.roles = roles;
    setup.restPose = restPose.size() == model.dofCount() ? model.clamp(restPose) : readyPose(model, roles, model.clamp(Eigen::VectorXd::Zero(model.dofCount())));
    KinematicsData data(model);
    forwardKinematics(model, data, setup.restPose);

    const bool legged = !roles.feet.empty();
    // the world's axes are the root's; the ground is under the lowest sole (legged) or the lowest point
    double ground = 0.0;
    if (legged) {
        ground = std::numeric_limits<double>::infinity();
        for (const Foot& foot : roles.feet)
            ground = std::min(ground, (data.linkInRoot[foot.link] * foot.soleInLink).z());
        setup.anchor.link = roles.feet[std::clamp(roles.anchorFoot, 0, int(roles.feet.size()) - 1)].link;
    } else {
        setup.anchor.link = roles.kind == RobotKind::Wheeled || roles.kind == RobotKind::Arm ? roles.base : 0;
        if (roles.kind == RobotKind::Wheeled)
            ground = Analysis(model, options).zmin; // the wheels' lowest points
    }
    setup.anchor.linkInWorld = Eigen::Translation3d(0.0, 0.0, -ground) * data.linkInRoot[setup.anchor.link];
    if (legged && roles.feet[std::clamp(roles.anchorFoot, 0, int(roles.feet.size()) - 1)].flat) {
        // the anchor sole flat on the ground, its heading kept (a robot whose zero pose leans
        // stands on its feet), then the lowest sole at z = 0
        const Eigen::Matrix3d R = data.linkInRoot[setup.anchor.link].linear();
        const double heading = std::atan2(R(1, 0), R(0, 0));
        const Foot& anchorFoot = roles.feet[std::clamp(roles.anchorFoot, 0, int(roles.feet.size()) - 1)];
        Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
        level.linear() = Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        const Eigen::Vector3d soleAt = data.linkInRoot[setup.anchor.link] * anchorFoot.soleInLink;
        level.translation() = Eigen::Vector3d(soleAt.x(), soleAt.y(), 0.0) - level.linear() * anchorFoot.soleInLink;
        const Eigen::Isometry3d rootInLevel = level * data.linkInRoot[setup.anchor.link].inverse();
        double lowest = std::numeric_limits<double>::infinity();
        for (const Foot& foot : roles.feet)
            lowest = std::min(lowest, (rootInLevel * data.linkInRoot[foot.link] * foot.soleInLink).z());
        level.translation().z() -= lowest;
        setup.anchor.linkInWorld = level;
    }
    const int base = setup.anchor.link;
    const Eigen::Isometry3d worldInBase = setup.anchor.linkInWorld.inverse();
    const Eigen::Isometry3d rootInWorld = setup.anchor.linkInWorld * data.linkInRoot[base].inverse();

    // support polygon: the feet's contacts in the world
    if (legged) {
        std::vector<Eigen::Vector2d> contacts;
        for (const Foot& foot : roles.feet)
            for (const auto& corner : foot.contactInLink) {
                const Eigen::Vector3d p = rootInWorld * (data.linkInRoot[foot.link] * corner);
                contacts.emplace_back(p.x(), p.y());
            }
        setup.supportPolygon = convexHull(contacts);
    }

    TaskStack& stack = setup.stack.stack;
    auto relative = [&](int link) { return relativeTransform(model, data, base, link); };
    auto addPose = [&](const std::string& id, const std::string& label, int level, int link, const Eigen::Vector3d& point, bool orientation) {
        Task task;
        task.id = id;
        task.name = label;
        task.kind = orientation ? TaskKind::Pose : TaskKind::Position;
        task.level = level;
        task.base = base;
        task.link = link;
        task.pointInLink = point;
        const Eigen::Isometry3d T = relative(link);
        task.targetPosition = T * point;
        task.targetOrientation = Eigen::Quaterniond(T.linear()).normalized();
        stack.tasks.push_back(task);
    };
    int level = 1;
    if (legged) {
        for (int i = 0; i < int(roles.feet.size()); ++i) {
            const Foot& foot = roles.feet[i];
            if (i == roles.anchorFoot)
                continue;
            std::string id = i == roles.leftFoot ? "left_foot" : i == roles.rightFoot ? "right_foot" : "foot_" + model.links[foot.link].name;
            addPose(id, name(model, foot.link) + " pinned", 1, foot.link, foot.soleInLink, foot.flat);
        }
        if (model.totalMass > 0.0) {
            Task com;
            com.id = "balance";
            com.name = "centre of mass over the support polygon";
            com.kind = TaskKind::CenterOfMass;
            com.level = 2;
            com.base = base;
            // x/y of the world (z is free), the target where it stands, or inside (balancePoint)
            com.linearAxes = AxisSelection::line(2, worldInBase.linear());
            const Eigen::Vector3d comWorld = rootInWorld * centerOfMass(model, data, 0);
            const Eigen::Vector2d over = balancePoint(setup.supportPolygon, comWorld.head<2>());
            com.targetPosition = worldInBase * Eigen::Vector3d(over.x(), over.y(), comWorld.z());
            stack.tasks.push_back(com);
        } else {
            setup.warnings.push_back(Warning{model.sourcePath, "", "the robot has no mass: no centre-of-mass task"});
        }
        level = 3;
    }
    // hands, tools, head: ready for dragging
    for (const int tool : roles.tools) {
        const std::string id = tool == roles.leftHand ? "left_hand" : tool == roles.rightHand ? "right_hand" : "tool_" + model.links[tool].name;
        if (legged)
            addPose(id, name(model, tool), level, tool, Eigen::Vector3d::Zero(), false);
        else
            addPose(id, name(model, tool) + " pose", level, tool, Eigen::Vector3d::Zero(), true);
    }
    if (roles.head >= 0 && roles.head != base) {
        Task head;
        head.id = "head";
        head.name = name(model, roles.head) + " orientation";
        head.kind = TaskKind::Orientation;
        head.level = level;
        head.base = base;
        head.link = roles.head;
        head.targetOrientation = Eigen::Quaterniond(relative(roles.head).linear()).normalized();
        stack.tasks.push_back(head);
    }
    if (legged && roles.tools.empty() && roles.trunk >= 0 && roles.trunk != base)
        addPose("trunk", name(model, roles.trunk) + " position", level, roles.trunk, Eigen::Vector3d::Zero(), false);
    if (!stack.tasks.empty())
        ++level;
    Task rest;
    rest.id = "rest";
    rest.name = "rest pose";
    rest.kind = TaskKind::Posture;
    rest.level = level;
    rest.weight = 0.1;
    rest.restPose = setup.restPose;
    if (legged)
        rest.restWeights = nearerChainFirst(model, roles);
    stack.tasks.push_back(rest);
    if (legged && roles.feet.size() >= 2) {
        // the pinned feet must stay where they are: a tight tolerance on every level
        setup.stack.options.tolerance = 1e-7;
    }
    return setup;
}

Eigen::VectorXd namedPoseConfiguration(const Model& model, const NamedPose& pose)
{
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (const auto& [joint, value] : pose.joints)
        if (const int dof = model.findDof(joint); dof >= 0)
            q[dof] = value;
    return model.clamp(q);
}

RobotSetup setupRobot(const Model& model, const Srdf* srdf, const SetupOptions& options)
{
    RobotRoles roles = detectRoles(model, options);
    std::vector<std::string> changes;
    if (srdf)
        changes = applySrdfRoles(model, *srdf, roles);
    roles.notes.insert(roles.notes.end(), changes.begin(), changes.end());
    RobotSetup setup = buildSetup(model, roles, {}, options);
    if (srdf) {
        for (const auto& state : srdf->groupStates)
            setup.namedPoses.push_back(NamedPose{state.name, state.joints});
    }
    if (roles.kind == RobotKind::Humanoid && (roles.leftHand < 0 || roles.head < 0))
        setup.warnings.push_back(Warning{model.sourcePath, "", std::string("no ") + (roles.leftHand < 0 ? "left/right hands" : "head") +
                                                             " found: edit the roles in the Robot setup dialog"});
    // contact warnings from the feet
    bool pointContacts = false;
    for (const Foot& foot : roles.feet)
        pointContacts = pointContacts || (foot.flat && foot.contactInLink.size() < 3);
    if (!pointContacts)
        return setup;
    const Analysis a(model, options);
    for (const Foot& foot : roles.feet) {
        bool exact = true;
        for (int l = foot.link; l >= 0 && !a.movable(l); l = model.links[l].parentLink)
            exact = exact && a.exactPoints[l];
        if (foot.flat && foot.contactInLink.size() < 3 && !exact)
            setup.warnings.push_back(Warning{model.sourcePath, "link '" + model.links[foot.link].name + "'",
                                             options.readMesh ? "the foot's meshes cannot be read for its contact: the support is taken at the sole point"
                                                             : "the foot's meshes cannot be read for its contact (only STL can without a mesh reader): the support is taken at the sole point"});
    }
    return setup;
}

bool insidePolygon(const std::vector<Eigen::Vector2d>& polygon, const Eigen::Vector2d& point, double tolerance)
{
    if (polygon.empty())
        return false;
    auto segmentDistance = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
        const Eigen::Vector2d ab = b - a;
        const double t = ab.squaredNorm() > 0 ? std::clamp((point - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
        return (a + t * ab - point).norm();
    };
    double distance = std::numeric_limits<double>::infinity();
    bool inside = polygon.size() >= 3;
    for (std::size_t i = 0; i < polygon.size(); ++i) {
        const auto& a = polygon[i];
        const auto& b = polygon[(i + 1) % polygon.size()];
        distance = std::min(distance, segmentDistance(a, b));
        const double cross = (b.x() - a.x()) * (point.y() - a.y()) - (b.y() - a.y()) * (point.x() - a.x());
        inside = inside && cross >= 0.0;
    }
    return inside || distance <= tolerance;
}

// ---------------------------------------------------------------------------------------------
// JSON

namespace {

nlohmann::json vector3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

} // namespace

nlohmann::json rolesToJson(const Model& model, const RobotRoles& roles)
{
    nlohmann::json json = nlohmann::json::object();
    auto link = [&](const char* key, int index) {
        if (index >= 0)
            json[key] = model.links[index].name;
    };
    if (roles.leftFoot >= 0)
        json["left_foot"] = model.links[roles.feet[roles.leftFoot].link].name;
    if (roles.rightFoot >= 0)
        json["right_foot"] = model.links[roles.feet[roles.rightFoot].link].name;
    link("left_hand", roles.leftHand);
    link("right_hand", roles.rightHand);
    link("head", roles.head);
    link("trunk", roles.trunk);
    if (roles.feet.empty())
        link("base", roles.base);
    if (!roles.feet.empty()) {
        json["feet"] = nlohmann::json::array();
        json["contacts"] = nlohmann::json::array();
        for (const Foot& foot : roles.feet) {
            json["feet"].push_back(model.links[foot.link].name);
            nlohmann::json polygon = nlohmann::json::array();
            for (const auto& corner : foot.contactInLink)
                polygon.push_back(vector3(corner));
            json["contacts"].push_back({{"link", model.links[foot.link].name}, {"sole", vector3(foot.soleInLink)}, {"polygon", polygon}, {"flat", foot.flat}});
        }
        json["anchor_foot"] = model.links[roles.feet[roles.anchorFoot].link].name;
    }
    if (!roles.tools.empty()) {
        json["tools"] = nlohmann::json::array();
        for (const int tool : roles.tools)
            json["tools"].push_back(model.links[tool].name);
    }
    if (!roles.wheels.empty()) {
        json["wheels"] = nlohmann::json::array();
        for (const int wheel : roles.wheels)
            json["wheels"].push_back(model.links[wheel].name);
    }
    return json;
}

Result<RobotRoles> rolesFromJson(const Model& model, const nlohmann::json& json, const std::string& file, const std::string& jsonPath)
{
    auto path = [&](const std::string& key) { return jsonPath.empty() ? key : jsonPath + "." + key; };
    if (!json.is_object())
        return Error{file, jsonPath, "expected an object"};
    RobotRoles roles;
    if (json.contains("kind") && !json["kind"].is_string())
        return Error{file, path("kind"), "expected a robot kind (\"humanoid\", \"quadruped\", …)"};
    const std::string kind = json.value("kind", std::string("other"));
    if (!robotKindFromString(kind, roles.kind))
        return Error{file, path("kind"), "unknown robot kind '" + kind + "'"};
    const nlohmann::json& r = json.contains("roles") ? json["roles"] : nlohmann::json::object();
    std::optional<Error> failure;
    auto link = [&](const nlohmann::json& value, const std::string& where) {
        if (!value.is_string()) {
            failure = Error{file, where, "expected a link name"};
            return -1;
        }
        const int index = model.findLink(value.get<std::string>());
        if (index < 0)
            failure = Error{file, where, "the robot has no link '" + value.get<std::string>() + "'"};
        return index;
    };
    const std::string rolesPath = path("roles");
    auto optionalLink = [&](const char* key) { return r.contains(key) ? link(r[key], rolesPath + "." + key) : -1; };
    roles.leftHand = optionalLink("left_hand");
    roles.rightHand = optionalLink("right_hand");
    roles.head = optionalLink("head");
    roles.trunk = optionalLink("trunk");
    roles.base = r.contains("base") ? optionalLink("base") : std::max(0, roles.trunk);
    if (r.contains("contacts") && r["contacts"].is_array()) {
        for (std::size_t i = 0; i < r["contacts"].size(); ++i) {
            const nlohmann::json& c = r["contacts"][i];
            const std::string where = rolesPath + ".contacts[" + std::to_string(i) + "]";
            Foot foot;
            foot.link = c.contains("link") ? link(c["link"], where + ".link") : -1;
            if (foot.link < 0 && !failure)
                failure = Error{file, where + ".link", "missing"};
            auto readVector = [&](const nlohmann::json& v, const std::string& at) {
                Eigen::Vector3d out = Eigen::Vector3d::Zero();
                if (!v.is_array() || v.size() != 3 || !v[0].is_number() || !v[1].is_number() || !v[2].is_number())
                    failure = Error{file, at, "expected [x, y, z] in metres"};
                else
                    out = Eigen::Vector3d(v[0].get<double>(), v[1].get<double>(), v[2].get<double>());
                return out;
            };
            if (c.contains("sole"))
                foot.soleInLink = readVector(c["sole"], where + ".sole");
            if (c.contains("polygon") && c["polygon"].is_array())
                for (std::size_t k = 0; k < c["polygon"].size(); ++k)
                    foot.contactInLink.push_back(readVector(c["polygon"][k], where + ".polygon[" + std::to_string(k) + "]"));
            if (c.contains("flat") && !c["flat"].is_boolean() && !failure)
                failure = Error{file, where + ".flat", "expected true or false"};
            foot.flat = c.contains("flat") && c["flat"].is_boolean() ? c["flat"].get<bool>() : true;
            roles.feet.push_back(foot);
        }
    }
    auto footIndex = [&](const char* key) {
        if (!r.contains(key))
            return -1;
        const int l = link(r[key], rolesPath + "." + key);
        for (int i = 0; i < int(roles.feet.size()); ++i)
            if (roles.feet[i].link == l)
                return i;
        if (!failure)
            failure = Error{file, rolesPath + "." + key, "is not one of the contacts"};
        return -1;
    };
    roles.leftFoot = footIndex("left_foot");
    roles.rightFoot = footIndex("right_foot");
    roles.anchorFoot = std::max(0, footIndex("anchor_foot"));
    for (const char* key : {"tools", "wheels"}) {
        if (!r.contains(key))
            continue;
        if (!r[key].is_array())
            return Error{file, rolesPath + "." + key, "expected an array of link names"};
        for (std::size_t i = 0; i < r[key].size(); ++i) {
            const int l = link(r[key][i], rolesPath + "." + key + "[" + std::to_string(i) + "]");
            (std::string_view(key) == "tools" ? roles.tools : roles.wheels).push_back(l);
        }
    }
    if (failure)
        return *failure;
    return roles;
}

nlohmann::json setupToJson(const Model& model, const RobotSetup& setup)
{
    nlohmann::json json;
    json["kind"] = std::string(toString(setup.roles.kind));
    json["roles"] = rolesToJson(model, setup.roles);
    json["support"] = nlohmann::json::array();
    for (const auto& p : setup.supportPolygon)
        json["support"].push_back({p.x(), p.y()});
    json["support_frame"] = "world";
    const Eigen::Quaterniond q(setup.anchor.linkInWorld.linear());
    json["anchor"] = {{"link", model.links[setup.anchor.link].name},
                      {"position", vector3(setup.anchor.linkInWorld.translation())},
                      {"orientation", {{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}}};
    json["stack"] = stackToJson(model, setup.stack);
    json["named_poses"] = nlohmann::json::array();
    for (const NamedPose& pose : setup.namedPoses) {
        nlohmann::json joints = nlohmann::json::object();
        for (const auto& [joint, value] : pose.joints)
            joints[joint] = value;
        json["named_poses"].push_back({{"name", pose.name}, {"joints", joints}});
    }
    json["notes"] = setup.roles.notes;
    json["warnings"] = nlohmann::json::array();
    for (const Warning& warning : setup.warnings)
        json["warnings"].push_back(warning.where.empty() ? warning.reason : warning.where + ": " + warning.reason);
    json["units"] = {{"length", "m"}, {"angle", "rad"}};
    return json;
}

void applySetup(const Model& model, const RobotSetup& setup, Project& project)
{
    project.anchorLink = model.links[setup.anchor.link].name;
    project.anchorInWorld = setup.anchor.linkInWorld;
    std::vector<Task> tasks;
    for (const Task& task : project.stack.stack.tasks)
        if (task.kind == TaskKind::LoopClosure)
            tasks.push_back(task);
    for (const Task& task : setup.stack.stack.tasks)
        tasks.push_back(task);
    project.stack.stack.tasks = std::move(tasks);
    project.stack.options = setup.stack.options;
    project.contacts.clear();
    for (const Foot& foot : setup.roles.feet) {
        ContactSurface contact;
        contact.link = model.links[foot.link].name;
        for (const auto& corner : foot.contactInLink)
            contact.polygon.emplace_back(corner.x(), corner.y());
        project.contacts.push_back(std::move(contact));
    }
    nlohmann::json setupJson = {{"kind", std::string(toString(setup.roles.kind))}, {"roles", rolesToJson(model, setup.roles)}};
    if (!setup.namedPoses.empty()) {
        setupJson["named_poses"] = nlohmann::json::array();
        for (const NamedPose& pose : setup.namedPoses) {
            nlohmann::json joints = nlohmann::json::object();
            for (const auto& [joint, value] : pose.joints)
                joints[joint] = value;
            setupJson["named_poses"].push_back({{"name", pose.name}, {"joints", joints}});
        }
    }
    if (!setup.restPoseName.empty())
        setupJson["rest_pose"] = setup.restPoseName;
    project.extra["setup"] = std::move(setupJson);
}

std::vector<NamedPose> projectNamedPoses(const Project& project)
{
    std::vector<NamedPose> poses;
    const auto setup = project.extra.find("setup");
    if (setup == project.extra.end() || !setup->is_object())
        return poses;
    const auto named = setup->find("named_poses");
    if (named == setup->end() || !named->is_array())
        return poses;
    for (const auto& entry : *named) {
        if (!entry.is_object() || !entry.contains("name") || !entry["name"].is_string() || !entry.contains("joints") || !entry["joints"].is_object())
            continue; // a hand-edited entry that is not a pose: left out, the others stay offered
        NamedPose pose;
        pose.name = entry["name"].get<std::string>();
        for (const auto& [joint, value] : entry["joints"].items())
            if (value.is_number() && std::isfinite(value.get<double>()))
                pose.joints.emplace_back(joint, value.get<double>());
        poses.push_back(std::move(pose));
    }
    return poses;
}

std::string projectRestPoseName(const Project& project)
{
    const auto setup = project.extra.find("setup");
    if (setup == project.extra.end() || !setup->is_object())
        return {};
    const auto name = setup->find("rest_pose");
    return name != setup->end() && name->is_string() ? name->get<std::string>() : std::string();
}

Result<RobotRoles> projectRoles(const Model& model, const Project& project)
{
    if (!project.extra.contains("setup"))
        return Error{"", "setup", "the project has no robot setup"};
    return rolesFromJson(model, project.extra["setup"], "", "setup");
}

} // namespace marionette

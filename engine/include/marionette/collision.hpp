#pragma once
// The self-collision model: every link's <collision> geometry (its <visual> where it has none)
// as convex polytopes in the link's frame, and the link pairs worth checking.
//
//  - boxes are exact; cylinders and spheres become polytopes circumscribing them (32 sides, a
//    twice-subdivided icosahedron), so a distance is never larger than the true one by more than
//    0.5 % of the radius; meshes are reduced to their convex hull (qhull);
//  - distances, contacts and witness points come from FCL (GJK/EPA through libccd);
//  - pairs are disabled the way MoveIt's setup assistant does it: adjacent links (parent and
//    child, links without geometry skipped over), pairs in contact at the zero pose, and pairs in
//    contact in every (≥ 95 %) or in none of a few thousand random configurations; the SRDF's
//    <disable_collisions> and the user's choices (saved in the project) come on top.
//
// Built once per robot, then only read; CollisionData is the workspace of one thread.
// Lengths in metres; witness points in the root link's frame.

#include "marionette/kinematics.hpp"
#include "marionette/model.hpp"
#include "marionette/result.hpp"

#include <Eigen/Core>
#include <array>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

struct ConvexPolytope {
    std::vector<Eigen::Vector3d> vertices;     // m, link frame
    std::vector<std::array<int, 3>> triangles; // counter-clockwise seen from outside
};

// Convex hull of points through qhull (joggled, so flat or repeated points still give a solid);
// an error when fewer than 4 distinct points are given.
Result<ConvexPolytope> convexHullOf(const std::vector<Eigen::Vector3d>& points);

struct CollisionShape {
    int link = -1;
    ConvexPolytope hull;
    std::string source; // e.g. "collision 0 (box)", "visual 1 (meshes/torso.stl)"
};

// Why a pair of links is (not) checked.
enum class PairState {
    Enabled,         // checked
    Adjacent,        // parent and child
    InContactAtZero, // touching at the zero pose (MoveIt's "default")
    AlwaysInContact, // in contact in ≥ 95 % of the random configurations
    NeverInContact,  // in contact in none of them
    Srdf,            // the SRDF's <disable_collisions>
    UserDisabled,    // switched off by the user
    UserEnabled,     // switched on by the user although the analysis would disable it
};

std::string_view toString(PairState state);
bool checked(PairState state);

struct CollisionPair {
    int first = -1;  // link index, first < second
    int second = -1;
    PairState state = PairState::Enabled;
};

// Reads a mesh file's vertex positions in the file's frame and units; an error names the file.
using MeshPointsReader = std::function<Result<std::vector<Eigen::Vector3d>>(const std::string& path)>;

struct CollisionBuildOptions {
    MeshPointsReader readMesh; // may be empty: mesh geometry is then skipped with a warning
    int samples = 3000;        // random configurations for the always / never analysis; 0 skips it
    unsigned seed = 1;         // of the random configurations: the same seed gives the same pairs
    std::vector<std::array<std::string, 2>> srdfDisabled; // link names
    std::function<void(int, int)> progress;               // (samples done, samples in all)
};

// One link pair's choice as the project saves it.
struct PairChoice {
    std::string first, second; // link names
    bool enabled = true;
};

namespace detail {
struct FclGeometry; // FCL's objects, kept out of this header
}

struct CollisionModel {
    std::vector<CollisionShape> shapes;         // by link, then source order
    std::vector<std::vector<int>> linkShapes;   // per link: indices into shapes
    std::vector<CollisionPair> pairs;           // every pair of links that both have shapes
    std::vector<Warning> warnings;              // geometry that could not be used
    std::shared_ptr<const detail::FclGeometry> fcl;

    // The pair of two links, or null when one of them has no shape.
    const CollisionPair* findPair(int a, int b) const;
    int enabledPairCount() const;
};

// Builds the shapes and classifies the pairs. Fails only on a model without any geometry to use.
Result<CollisionModel> buildCollisionModel(const Model& model, const CollisionBuildOptions& options = {});

// Applies the user's choices (unknown link names are warnings, not errors).
std::vector<Warning> applyPairChoices(const Model& model, CollisionModel& collision, const std::vector<PairChoice>& choices);

// The shapes placed at one configuration: the workspace of distance queries.
class CollisionData {
public:
    explicit CollisionData(const CollisionModel& collision);
    ~CollisionData();
    CollisionData(const CollisionData&) = delete;
    CollisionData& operator=(const CollisionData&) = delete;

    struct Impl;
    Impl& impl() { return *m_impl; }

private:
    std::unique_ptr<Impl> m_impl;
};

struct PairDistance {
    int pair = -1;          // index into CollisionModel::pairs
    double distance = 0.0;  // m; negative: penetration depth
    Eigen::Vector3d pointOnFirst = Eigen::Vector3d::Zero();  // root frame
    Eigen::Vector3d pointOnSecond = Eigen::Vector3d::Zero(); // root frame
};

// Places every shape at the kinematics in `data` (call forwardKinematics first).
void placeShapes(const CollisionModel& collision, const KinematicsData& data, CollisionData& workspace);

// Distance of every checked pair whose shapes' bounding boxes come within `within` (m) of each
// other, into `out` (cleared first). Call placeShapes first.
void pairDistances(const CollisionModel& collision, CollisionData& workspace, double within, std::vector<PairDistance>& out);
// The same for the listed pairs only (indices into CollisionModel::pairs), one result each, in
// their order: distance infinity for a pair whose shapes do not come within `within`.
void pairDistances(const CollisionModel& collision, CollisionData& workspace, double within, const std::vector<int>& pairs, std::vector<PairDistance>& out);

// Whether two links touch (any shape of one against any of the other). Call placeShapes first.
bool linksInContact(const CollisionModel& collision, CollisionData& workspace, int first, int second);

struct Project;

// What the collision model of a project depends on besides its robot: the project's path (an
// SRDF is found relative to it), its SRDF and the user's pair choices. Equal keys, equal models.
std::string collisionModelKey(const Project& project, const std::string& projectPath);

// The collision model a project checks with: the analysis, the project's SRDF
// (collision.srdf, relative to the project file at `projectPath`) and the user's pair choices.
// Warnings (geometry left out, unknown links) go to `warnings`.
Result<CollisionModel> projectCollisionModel(const Project& project, const Model& model, const std::string& projectPath,
                                             const CollisionBuildOptions& options, std::vector<Warning>& warnings);

// Reads <disable_collisions link1=".." link2=".."/> from an SRDF file (a small reader of its
// own: only these elements are needed here).
Result<std::vector<std::array<std::string, 2>>> readSrdfDisabledPairs(const std::string& path);

} // namespace marionette

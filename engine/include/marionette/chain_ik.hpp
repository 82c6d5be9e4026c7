#pragma once
// Pose inverse kinematics for one chain base → tip, for batches of queries (thesis ch. 3, 7).
//
// The chain is extracted once from the model into a compact, immutable ChainModel holding only
// the joints on the tree path between the two links (possibly through a turnaround, as in
// relativeTransform). The solver is damped least squares with Sugihara's adaptive damping
// (λ = E + bias, a step is accepted only when it lowers E), joint limits enforced by projection,
// and random restarts inside the time budget.
//
// Frames: targets and results are ^base T_tip, the tip link's frame seen from the base link.
// Variables: one per degree of freedom driving a joint on the path (chain order, base → tip);
// their limits are the URDF limits of the joints that own those degrees of freedom.
// Thread safety: a ChainModel is only read; use one ChainIkSolver per thread.

#include "marionette/model.hpp"
#include "marionette/result.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace marionette {

// One movable joint of a chain. Its motion frame is chosen so that it turns about (or slides
// along) its local z axis: T = before · Rz(value) (or · Tz(value)), value = scale · q[variable] + offset,
// where before = (beforeRotation, beforeTranslation) is stored apart for stride-free 3 × 3 products.
struct ChainJoint {
    Eigen::Matrix3d beforeRotation = Eigen::Matrix3d::Identity(); // previous motion frame → this one
    Eigen::Vector3d beforeTranslation = Eigen::Vector3d::Zero();  // m, in the previous motion frame
    bool prismatic = false;
    int variable = 0;     // index into the chain's variables
    double scale = 1.0;   // ±mimic multiplier; negative for joints crossed towards the root
    double offset = 0.0;  // rad or m
    int modelJoint = -1;  // index of the joint in the Model
};

struct ChainModel {
    int base = -1; // link indices in the Model
    int tip = -1;
    std::vector<ChainJoint> joints;                         // path order, base → tip
    Eigen::Isometry3d tipInLast = Eigen::Isometry3d::Identity(); // tip frame in the last motion frame
    std::vector<int> dofs;                                  // model dof of each variable
    std::vector<std::string> variableNames;                 // name of the joint owning each variable
    Eigen::VectorXd lower;                                  // per variable (rad or m), -inf if unbounded
    Eigen::VectorXd upper;                                  // per variable (rad or m), +inf if unbounded

    int variableCount() const { return static_cast<int>(dofs.size()); }
    // The middle of each variable's range, 0 where a side is unbounded.
    Eigen::VectorXd midConfiguration() const;
    // Clamps into the limits.
    Eigen::VectorXd clamp(const Eigen::VectorXd& q) const;
    bool withinLimits(const Eigen::VectorXd& q) const;
    // -1 when no variable has this joint name.
    int findVariable(std::string_view jointName) const;
};

// The chain between two links of the model. Errors name the link that is unknown, or say that
// the path has no movable joint.
Result<ChainModel> extractChain(const Model& model, std::string_view base, std::string_view tip);
Result<ChainModel> extractChain(const Model& model, int base, int tip);

// ^base T_tip for chain variables q (size variableCount()). Allocates nothing.
Eigen::Isometry3d chainForwardKinematics(const ChainModel& chain, const Eigen::VectorXd& q);

// The distance between two poses: position error (m) and angle of the error rotation (rad).
struct PoseError {
    double position = 0.0;
    double rotation = 0.0;
};
PoseError poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& pose);

struct ChainIkOptions {
    double timeoutMs = 5.0;      // wall-clock budget per query, restarts included
    double tolerance = 1e-5;     // on both the position error (m) and the rotation error (rad)
    long maxIterations = 100000; // over all restarts of one query
    std::uint64_t randomSeed = 42; // restarts draw from a generator seeded with this per query
};

struct ChainIkResult {
    Eigen::VectorXd joints;     // per chain variable (rad or m), always within the limits
    double positionError = 0.0; // m, |p_target − p(joints)|
    double rotationError = 0.0; // rad, angle of R_target · R(joints)ᵀ
    long iterations = 0;        // solver steps over all attempts
    int restarts = 0;           // random restarts after the first attempt
    double timeUs = 0.0;        // wall-clock time of the query (µs)
    bool success = false;       // both errors below the tolerance within the budget
};

// Solves pose queries for one chain; allocates its workspace once. One solver per thread.
class ChainIkSolver {
public:
    explicit ChainIkSolver(ChainModel chain);
    ~ChainIkSolver();
    ChainIkSolver(ChainIkSolver&&) noexcept;
    ChainIkSolver& operator=(ChainIkSolver&&) noexcept;
    ChainIkSolver(const ChainIkSolver&) = delete;
    ChainIkSolver& operator=(const ChainIkSolver&) = delete;

    const ChainModel& chain() const;

    // Moves the tip to `target` (^base T_tip) starting from `seed` (chain variables, clamped into
    // the limits). A target or seed that is not finite is refused: success false, errors +inf.
    // Writes into `result`, whose joints are resized only when their size differs: with a
    // reused result the query allocates nothing.
    void solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, const ChainIkOptions& options,
               ChainIkResult& result);
    ChainIkResult solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                        const ChainIkOptions& options = {});

private:
    struct Workspace;
    std::unique_ptr<Workspace> m_workspace;
};

} // namespace marionette

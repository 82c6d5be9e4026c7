#include "marionette/chain_ik.hpp"

#include <Eigen/Cholesky>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <random>

namespace marionette {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A rotation whose third column is the unit vector `axis`, so that turning about `axis` is
// turning about z in the rotated frame. Exact for ±x, ±y, ±z.
Eigen::Matrix3d alignZ(const Eigen::Vector3d& axis)
{
    const Eigen::Vector3d seed = std::abs(axis.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    const Eigen::Vector3d u = (seed - axis * axis.dot(seed)).normalized();
    Eigen::Matrix3d rotation;
    rotation.col(0) = u;
    rotation.col(1) = axis.cross(u);
    rotation.col(2) = axis;
    return rotation;
}

Eigen::Isometry3d rotationOnly(const Eigen::Matrix3d& rotation)
{
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = rotation;
    return out;
}

// Rotation vector (axis · angle, |angle| ≤ π) of a unit quaternion, and its angle.
inline Eigen::Vector3d logQuaternion(Eigen::Quaterniond q, double& angle)
{
    if (q.w() < 0.0)
        q.coeffs() = -q.coeffs();
    const double sine = q.vec().norm(); // sin(angle / 2)
    angle = 2.0 * std::atan2(sine, q.w());
    // near identity angle / sin(angle / 2) → 2: no division by a vanishing sine
    return sine > 1e-12 ? Eigen::Vector3d((angle / sine) * q.vec()) : Eigen::Vector3d(2.0 * q.vec());
}

} // namespace

Eigen::VectorXd ChainModel::midConfiguration() const
{
    Eigen::VectorXd q(variableCount());
    for (int v = 0; v < variableCount(); ++v)
        q[v] = std::isfinite(lower[v]) && std::isfinite(upper[v]) ? 0.5 * (lower[v] + upper[v]) : 0.0;
    return clamp(q);
}

Eigen::VectorXd ChainModel::clamp(const Eigen::VectorXd& q) const
{
    assert(q.size() == variableCount());
    return q.cwiseMax(lower).cwiseMin(upper);
}

bool ChainModel::withinLimits(const Eigen::VectorXd& q) const
{
    return q.size() == variableCount() && (q.array() >= lower.array()).all() && (q.array() <= upper.array()).all();
}

int ChainModel::findVariable(std::string_view jointName) const
{
    for (int v = 0; v < variableCount(); ++v) {
        if (variableNames[v] == jointName)
            return v;
    }
    return -1;
}

Result<ChainModel> extractChain(const Model& model, std::string_view base, std::string_view tip)
{
    const int baseLink = model.findLink(base);
    if (baseLink < 0)
        return Error{model.sourcePath, "--base", "no link named '" + std::string(base) + "' in the robot"};
    const int tipLink = model.findLink(tip);
    if (tipLink < 0)
        return Error{model.sourcePath, "--tip", "no link named '" + std::string(tip) + "' in the robot"};
    return extractChain(model, baseLink, tipLink);
}

Result<ChainModel> extractChain(const Model& model, int base, int tip)
{
    if (base < 0 || base >= model.linkCount() || tip < 0 || tip >= model.linkCount())
        return Error{model.sourcePath, "", "link index out of range"};
    const std::string pathName = "chain " + model.links[base].name + " → " + model.links[tip].name;
    if (base == tip)
        return Error{model.sourcePath, pathName, "base and tip are the same link"};

    // the path as a product of constant transforms and joint motions (eq. 2.5): up from the
    // base, ^child T_parent = Rot(a, −v) · T_ext⁻¹; then down to the tip, T_ext · Rot(a, v)
    struct Item {
        Eigen::Isometry3d constant = Eigen::Isometry3d::Identity();
        int joint = -1; // -1 for a constant
        double sign = 1.0;
    };
    std::vector<Item> items;
    const int turnaround = model.commonAncestor(base, tip);
    for (int l = base; l != turnaround; l = model.links[l].parentLink) {
        const Joint& joint = model.joints[model.links[l].parentJoint];
        if (joint.dof >= 0)
            items.push_back({Eigen::Isometry3d::Identity(), model.links[l].parentJoint, -1.0});
        items.push_back({joint.origin.inverse(Eigen::Isometry), -1, 1.0});
    }
    std::vector<int> down;
    for (int l = tip; l != turnaround; l = model.links[l].parentLink)
        down.push_back(l);
    std::reverse(down.begin(), down.end());
    for (const int l : down) {
        const Joint& joint = model.joints[model.links[l].parentJoint];
        items.push_back({joint.origin, -1, 1.0});
        if (joint.dof >= 0)
            items.push_back({Eigen::Isometry3d::Identity(), model.links[l].parentJoint, 1.0});
    }

    ChainModel chain;
    chain.base = base;
    chain.tip = tip;
    std::vector<double> lower, upper;
    // fold the constants into each joint's `before`, in frames turned so that every axis is z
    Eigen::Isometry3d pending = Eigen::Isometry3d::Identity();
    for (const Item& item : items) {
        if (item.joint < 0) {
            pending = pending * item.constant;
            continue;
        }
        const Joint& joint = model.joints[item.joint];
        const Eigen::Matrix3d align = alignZ(joint.axis.normalized());
        ChainJoint chainJoint;
        const Eigen::Isometry3d before = pending * rotationOnly(align);
        chainJoint.beforeRotation = before.linear();
        chainJoint.beforeTranslation = before.translation();
        chainJoint.prismatic = joint.type == JointType::Prismatic;
        chainJoint.scale = item.sign * joint.multiplier;
        chainJoint.offset = item.sign * joint.offset;
        chainJoint.modelJoint = item.joint;
        const auto found = std::find(chain.dofs.begin(), chain.dofs.end(), joint.dof);
        chainJoint.variable = static_cast<int>(found - chain.dofs.begin());
        if (found == chain.dofs.end()) {
            const Joint& owner = model.joints[model.dofJoints[joint.dof]];
            chain.dofs.push_back(joint.dof);
            chain.variableNames.push_back(owner.name);
            lower.push_back(owner.type == JointType::Continuous ? -kInf : owner.limits.lower);
            upper.push_back(owner.type == JointType::Continuous ? kInf : owner.limits.upper);
        }
        chain.joints.push_back(chainJoint);
        pending = rotationOnly(align.transpose());
    }
    chain.tipInLast = pending;
    if (chain.joints.empty())
        return Error{model.sourcePath, pathName, "no movable joint between the two links"};
    chain.lower = Eigen::Map<const Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
    chain.upper = Eigen::Map<const Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
    return chain;
}

namespace {

// The tip pose and each joint's axis and origin in the base frame, for one configuration.
struct ChainState {
    std::vector<Eigen::Vector3d> axis;   // per chain joint, unit, base frame
    std::vector<Eigen::Vector3d> origin; // per chain joint, m, base frame
    Eigen::Matrix3d tipRotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d tipPosition = Eigen::Vector3d::Zero();
    Eigen::Matrix<double, 6, 1> error = Eigen::Matrix<double, 6, 1>::Zero(); // target − tip: linear, angular
    double energy = 0.0;        // E = ½ eᵀe
    double positionError = 0.0; // m
    double rotationError = 0.0; // rad

    explicit ChainState(std::size_t joints) : axis(joints), origin(joints) {}
};

// ^base T_tip from the chain's motion frames; records the joints' axes and origins when asked.
template <bool recordJoints>
inline void chainPose(const ChainModel& chain, const Eigen::VectorXd& q, Eigen::Matrix3d& rotation,
                      Eigen::Vector3d& translation, ChainState* state)
{
    rotation.setIdentity();
    translation.setZero();
    for (std::size_t i = 0; i < chain.joints.size(); ++i) {
        const ChainJoint& joint = chain.joints[i];
        translation += rotation.lazyProduct(joint.beforeTranslation);
        rotation = rotation.lazyProduct(joint.beforeRotation).eval();
        if constexpr (recordJoints) {
            state->axis[i] = rotation.col(2);
            state->origin[i] = translation;
        }
        const double value = joint.scale * q[joint.variable] + joint.offset;
        if (joint.prismatic) {
            translation += value * rotation.col(2);
        } else {
            // rotation · Rz(value): only the first two columns turn
            double s, c;
            ::sincos(value, &s, &c);
            const Eigen::Vector3d x = rotation.col(0);
            rotation.col(0) = c * x + s * rotation.col(1);
            rotation.col(1) = c * rotation.col(1) - s * x;
        }
    }
    translation += rotation.lazyProduct(chain.tipInLast.translation());
    rotation = rotation.lazyProduct(chain.tipInLast.linear()).eval();
}

} // namespace

Eigen::Isometry3d chainForwardKinematics(const ChainModel& chain, const Eigen::VectorXd& q)
{
    assert(q.size() == chain.variableCount());
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    Eigen::Matrix3d rotation;
    Eigen::Vector3d translation;
    chainPose<false>(chain, q, rotation, translation, nullptr);
    pose.linear() = rotation;
    pose.translation() = translation;
    return pose;
}

PoseError poseError(const Eigen::Isometry3d& target, const Eigen::Isometry3d& pose)
{
    PoseError error;
    error.position = (target.translation() - pose.translation()).norm();
    const Eigen::Quaterniond difference = Eigen::Quaterniond(target.linear()) * Eigen::Quaterniond(pose.linear()).conjugate();
    logQuaternion(difference.normalized(), error.rotation);
    return error;
}

struct ChainIkSolver::Workspace {
    ChainModel chain;
    ChainState states[2];
    Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian; // 6 × n, base frame, linear rows first
    Eigen::Matrix<double, 6, 6> jjt;                   // J Jᵀ
    Eigen::Matrix<double, 6, Eigen::Dynamic> masked;   // J without the columns of blocked joints
    Eigen::Matrix<double, 6, 6> maskedJjt;
    Eigen::LLT<Eigen::Matrix<double, 6, 6>> llt;
    Eigen::VectorXd q, candidate, step, best;
    std::mt19937_64 random;

    explicit Workspace(ChainModel c)
        : chain(std::move(c))
        , states{ChainState(chain.joints.size()), ChainState(chain.joints.size())}
        , jacobian(6, chain.variableCount())
        , masked(6, chain.variableCount())
        , q(chain.variableCount())
        , candidate(chain.variableCount())
        , step(chain.variableCount())
        , best(chain.variableCount())
    {
    }

    // tip pose, joint frames and error for configuration `config` into `state`
    void evaluate(const Eigen::VectorXd& config, const Eigen::Vector3d& targetPosition,
                  const Eigen::Quaterniond& targetRotation, ChainState& state)
    {
        chainPose<true>(chain, config, state.tipRotation, state.tipPosition, &state);
        state.error.head<3>() = targetPosition - state.tipPosition;
        // rotation error R* Rᵀ as a rotation vector in the base frame
        const Eigen::Quaterniond tip(state.tipRotation);
        state.error.tail<3>() = logQuaternion(targetRotation * tip.conjugate(), state.rotationError);
        state.positionError = state.error.head<3>().norm();
        state.energy = 0.5 * state.error.squaredNorm();
    }

    // J (6 × n): column v = Σ over the joints driven by v of scale · [a × (p_tip − o); a]
    void computeJacobian(const ChainState& state)
    {
        jacobian.setZero();
        for (std::size_t i = 0; i < chain.joints.size(); ++i) {
            const ChainJoint& joint = chain.joints[i];
            auto column = jacobian.col(joint.variable);
            if (joint.prismatic) {
                column.head<3>() += joint.scale * state.axis[i];
            } else {
                column.head<3>() += joint.scale * state.axis[i].cross(state.tipPosition - state.origin[i]);
                column.tail<3>() += joint.scale * state.axis[i];
            }
        }
    }

    // step = Jᵀ (J Jᵀ + λ I)⁻¹ e, with jjt = J Jᵀ given
    void dampedStep(const Eigen::Matrix<double, 6, Eigen::Dynamic>& j, const Eigen::Matrix<double, 6, 6>& jjtOfJ, double lambda,
                    const Eigen::Matrix<double, 6, 1>& error)
    {
        Eigen::Matrix<double, 6, 6> damped = jjtOfJ;
        damped.diagonal().array() += lambda;
        llt.compute(damped);
        if (llt.info() != Eigen::Success) { // cannot happen with λ > 0; a zero step is rejected
            step.setZero();
            return;
        }
        const Eigen::Matrix<double, 6, 1> y = llt.solve(error);
        step.noalias() = j.transpose() * y;
    }

    // uniform within the limits; [−π, π] where a joint is unbounded
    void randomConfiguration(Eigen::VectorXd& out)
    {
        for (int v = 0; v < chain.variableCount(); ++v) {
            const double lo = std::isfinite(chain.lower[v]) ? chain.lower[v] : -M_PI;
            const double hi = std::isfinite(chain.upper[v]) ? chain.upper[v] : M_PI;
            out[v] = std::uniform_real_distribution<double>(lo, hi)(random);
        }
        out = out.cwiseMax(chain.lower).cwiseMin(chain.upper);
    }
};

ChainIkSolver::ChainIkSolver(ChainModel chain) : m_workspace(std::make_unique<Workspace>(std::move(chain))) {}
ChainIkSolver::~ChainIkSolver() = default;
ChainIkSolver::ChainIkSolver(ChainIkSolver&&) noexcept = default;
ChainIkSolver& ChainIkSolver::operator=(ChainIkSolver&&) noexcept = default;

const ChainModel& ChainIkSolver::chain() const { return m_workspace->chain; }

ChainIkResult ChainIkSolver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, const ChainIkOptions& options)
{
    ChainIkResult result;
    solve(target, seed, options, result);
    return result;
}

void ChainIkSolver::solve(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed, const ChainIkOptions& options,
                          ChainIkResult& result)
{
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = Clock::now();
    Workspace& w = *m_workspace;
    const ChainModel& chain = w.chain;
    const int n = chain.variableCount();
    assert(seed.size() == n);

    // eq. 3.24's ε, adaptive (Sugihara 2011): λ = μ · (E / 10 + bias), μ raised on a rejected step
    constexpr double energyScale = 0.1;
    constexpr double bias = 1e-9; // keeps J Jᵀ + λ I positive definite at singular configurations
    constexpr double muMax = 1e8;
    // restart when an attempt stalls: too many steps, or two accepted steps in a row lowering E by
    // less than a tenth each (tuned on arm6, arm7, UR5 and Panda: restarting early beats waiting)
    constexpr int attemptIterations = 100;
    constexpr double stallProgress = 0.1;
    constexpr int stallSteps = 2;

    const double budgetSeconds = options.timeoutMs / 1000.0;
    const auto elapsedSeconds = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
    const Eigen::Vector3d targetPosition = target.translation();
    const Eigen::Quaterniond targetRotation = Eigen::Quaterniond(target.linear()).normalized();
    const auto converged = [&](const ChainState& s) {
        return s.positionError < options.tolerance && s.rotationError < options.tolerance;
    };

    if (!target.matrix().allFinite() || !seed.allFinite()) { // refused, never iterated on
        result.joints = seed.allFinite() ? chain.clamp(seed) : chain.midConfiguration();
        result.positionError = result.rotationError = kInf;
        result.iterations = 0;
        result.restarts = 0;
        result.timeUs = 1e6 * elapsedSeconds();
        result.success = false;
        return;
    }
    w.random.seed(options.randomSeed);
    long iterations = 0;
    int restarts = 0;
    double bestEnergy = kInf;
    bool done = false;
    int current = 0;

    for (int attempt = 0; !done; ++attempt) {
        // the seed first, then uniform random configurations within the limits
        if (attempt == 0)
            w.q = seed.cwiseMax(chain.lower).cwiseMin(chain.upper);
        else {
            w.randomConfiguration(w.q);
            ++restarts;
        }
        w.evaluate(w.q, targetPosition, targetRotation, w.states[current]);
        if (w.states[current].energy < bestEnergy) {
            bestEnergy = w.states[current].energy;
            w.best = w.q;
        }
        if (converged(w.states[current])) {
            w.best = w.q; // converged beats a lower E that misses one tolerance
            break;
        }

        double mu = 1.0;
        int stalled = 0;
        bool jacobianFresh = false;
        for (int local = 0; local < attemptIterations; ++local) {
            // the clock costs a fifth of an iteration here: read it every eighth one
            if (iterations >= options.maxIterations || (iterations % 8 == 0 && elapsedSeconds() > budgetSeconds)) {
                done = true;
                break;
            }
            ChainState& now = w.states[current];
            ChainState& next = w.states[1 - current];
            if (!jacobianFresh) {
                w.computeJacobian(now);
                w.jjt.noalias() = w.jacobian * w.jacobian.transpose();
                jacobianFresh = true;
            }
            // eq. 3.12 / 3.24: Δq = Jᵀ (J Jᵀ + λ I)⁻¹ e, the damped pseudoinverse
            const double lambda = mu * (energyScale * now.energy + bias);
            w.dampedStep(w.jacobian, w.jjt, lambda, now.error);
            // ch. 7: a joint at a limit that the step pushes further out is held there and the
            // step is solved again with the other joints (its column removed)
            bool blocked = false;
            for (int v = 0; v < n; ++v) {
                if ((w.q[v] >= chain.upper[v] && w.step[v] > 0.0) || (w.q[v] <= chain.lower[v] && w.step[v] < 0.0)) {
                    if (!blocked)
                        w.masked = w.jacobian;
                    w.masked.col(v).setZero();
                    blocked = true;
                }
            }
            if (blocked) {
                w.maskedJjt.noalias() = w.masked * w.masked.transpose();
                w.dampedStep(w.masked, w.maskedJjt, lambda, now.error);
            }
            // ch. 7: project onto the joint limits
            w.candidate = (w.q + w.step).cwiseMax(chain.lower).cwiseMin(chain.upper);
            w.evaluate(w.candidate, targetPosition, targetRotation, next);
            ++iterations;

            if (next.energy < now.energy) { // accepted: the error went down
                const double progress = (now.energy - next.energy) / now.energy;
                w.q.swap(w.candidate);
                current = 1 - current;
                jacobianFresh = false;
                if (next.energy < bestEnergy) {
                    bestEnergy = next.energy;
                    w.best = w.q;
                }
                if (converged(next)) {
                    w.best = w.q;
                    done = true;
                    break;
                }
                mu = std::max(1.0, 0.5 * mu);
                stalled = progress < stallProgress ? stalled + 1 : 0;
                if (stalled >= stallSteps)
                    break;
            } else { // rejected (or not finite): damp harder
                mu *= 4.0;
                if (mu > muMax)
                    break;
            }
        }
        if (iterations >= options.maxIterations)
            done = true; // the budget is checked in the loop above, which each attempt enters
    }

    // report the best configuration found, evaluated afresh
    ChainState& final = w.states[1 - current];
    w.evaluate(w.best, targetPosition, targetRotation, final);
    if (result.joints.size() != n)
        result.joints.resize(n);
    result.joints = w.best;
    result.positionError = final.positionError;
    result.rotationError = final.rotationError;
    result.iterations = iterations;
    result.restarts = restarts;
    result.timeUs = 1e6 * elapsedSeconds();
    result.success = converged(final) && chain.withinLimits(w.best) && result.timeUs <= 1000.0 * options.timeoutMs;
}

} // namespace marionette

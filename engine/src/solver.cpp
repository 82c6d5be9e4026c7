// The whole-body solver. Every decomposition lives in this translation unit, so that only this
// file pays Eigen's decompositions' compile time (about a minute); hence its length.
//
// One iteration (listing 5.2 with the extensions of chapters 5–7):
//   for each level, loop closures first:
//     recompute the Jacobians of this level and of all levels above at the current q;
//     N = I − Ĵᵀ(ĴĴᵀ + εI)⁻¹Ĵ from the stacked Jacobian Ĵ of all levels above (eq. 5.10);
//     Δq = N³ (J N)† e (eq. 5.6, 5.7, 5.9), (J N)† through the SVD J N = U Σ Vᵀ (eq. 3.24; Eigen's
//       one-sided Jacobi SVD after a pivoting QR, never the eigendecomposition of (J N)(J N)ᵀ,
//       which squares the condition number) with Levenberg–Marquardt damping per singular
//       direction, λᵢ = ½ (uᵢᵀe)² + λ₀ (Sugihara 2011, applied direction by direction): a step
//       never exceeds 1/√2 along any direction and an unreachable component damps itself without
//       slowing the reachable ones; a level with more rows than the nullspace has dimensions
//       (the rest pose) takes that SVD in an orthonormal basis F of the nullspace,
//       J N = (J F) Fᵀ, unless the levels above are nearly singular; the N³ keeps the step out of
//       the levels above where N is far from idempotent (near their singularities);
//     joints on a limit that the step pushes beyond it are held there, and the step solved
//       again; joints that would then leave their limits are moved onto the limit and locked for
//       the rest of the level; the level is re-solved with the free joints, which also take over
//       the error the clamped joints leave behind, in this level and in the levels above
//       (listing 7.2); a joint an accepted step left on a limit it pushed it to stays held for
//       the levels below in that iteration (the active set of the levels above, as in
//       hierarchical QP: Escande, Mansard & Wieber 2014), so a lower level cannot pull it off
//       for the level above to push it back, a zigzag that never settles;
//     step-size control: the step (halved when needed) is accepted only if no level above grows
//       by more than 1e-10 over its value after its own step and either this level's residual
//       falls by a fraction of what its linear model promises (Armijo) or a level above at least
//       halved its residual (lexicographic acceptance, after Kanoun, Lamiraux & Wieber 2011);
//       when the second-order drift of a large step breaks the levels above, a stacked
//       Gauss–Newton step of those levels is applied at the trial point first (restoration); a
//       trial whose first-order or realised gain is at noise level (kNoiseTrade) and that raises
//       a level below is not taken; a level left with an error under levels within tolerance,
//       once its own step is refused, is held at its optimum: trials of the levels below may not
//       raise it beyond rounding (kHeldOptimumRise), since no restoration step wins it back;
//     a level converging linearly (a non-zero residual on a curved nullspace) is first offered
//       the extrapolated step α = 1 / (1 − ρ), ρ the signed ratio of its last two steps;
//     a level with a non-linear task whose residual fell by less than 10 % in three iterations in
//       a row (out of reach, or an optimum at a singularity: the second-order term Gauss–Newton
//       leaves out is as large as JᵀJ there), or of linear tasks in ten under levels all within
//       tolerance (the rest pose on a reached hand's curved manifold), takes Newton steps
//       instead: the Hessian of its Lagrangian ½‖e‖² + λᵀc (the levels above held, λ their
//       least-squares multipliers) by forward differences of the gradient,
//       (N H N + μI) v = N Jᵀe with a Levenberg–Marquardt μ
//       (Nielsen's update), the reduced-Hessian step of SQP (Nocedal & Wright, ch. 18),
//       shortened so that it stops on the first limit it meets (the ratio test of active-set
//       methods) rather than clamped; when that leaves it no descent step it is projected onto
//       the limits instead (Bertsekas 1982), and failing that the Gauss–Newton step is taken; a
//       Newton step the step-size control rejects, or one that shortening leaves at rounding
//       level, returns the level to Gauss–Newton, and so do twenty Newton iterations in a row
//       that lower the level by less than a relative 1e-3 (a restart of the method, which may
//       switch again later); a shortened step keeps its compensation of the clamped joints
//       whole, so it stays in the nullspace of the levels above.
//     a nonlinear level ten iterations into a run of Newton's steps that shrink by 0.6–0.8
//     along one direction is offered their sum too (a degenerate minimum);
//   - trades at rounding level are not taken: a trial that lowers its level by less than a
//     relative 1e-9 may not raise a level below (under levels within tolerance), nor, for a level
//     of linear tasks, a level above beyond rounding; one of a level left with an error under
//     levels within tolerance that lowers it by less than kNoiseTrade of the tolerance may not
//     raise a level above beyond rounding either; and no trial is kept whose realised gain is
//     below 1e-12 of its ½‖e‖².
// Stops when every task is within tolerance, or at the iteration or time budget, or when the
// iteration has settled (closest reachable, or limited by joint limits when joints were clamped):
// no level's extrapolated distance to its optimum exceeds half the tolerance (or the iteration
// lowered no level by a relative 1e-9: levels that win back what each other took), and ten
// iterations in a row moved no joint by more than 1e-10, or an iteration found no level with a
// step whose first-order gain exceeds 1e-12 of its ½‖e‖², or two in a row moved nothing (the
// next would repeat them), so that what is returned is a fixed point of the iteration. Before
// that last stop, a level that still has an error and whose J N has lost rank (fewer
// independent directions than its rows and the joints the levels above leave free: a stretched
// arm) may sit on a saddle where its gradient vanishes; it is nudged once per solve by 0.05 rad
// along a fixed direction projected into the nullspace of the levels above and off the
// directions it sees, both ways, restored onto the levels above, and the nudge is kept (and the
// solve goes on) when the level falls by more than a relative 1e-9 and by kNoiseTrade of the
// tolerance — a deterministic restart confined to what the first-order model cannot see.
//
// Not solved: of 9000 whole-body solves toward random hand targets no fix was traced on (3001 to
// 6000 of tests/bench/bench_reach 6000), 3 on iCub still spend the budget (hands 3–6 cm out of
// reach that slide along a nearly flat valley of their optimum, 5e-8 m an iteration) and 7 do not
// settle (docs/developer-guide.md).

#include "marionette/solver.hpp"

#include "marionette/task_kind.hpp"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <Eigen/QR>
#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <optional>

namespace marionette {

std::string_view toString(SolveStatus status)
{
    switch (status) {
    case SolveStatus::Converged: return "converged";
    case SolveStatus::ClosestReachable: return "closest_reachable";
    case SolveStatus::LimitedByJointLimits: return "limited_by_joint_limits";
    case SolveStatus::BudgetExhausted: return "budget_exhausted";
    }
    return "unknown";
}

namespace {

constexpr double kBaseDamping = 1e-10;      // λ₀ of the level pseudoinverses (units of σ²)
constexpr double kNullspaceDamping = 1e-10; // ε of the nullspace projectors (eq. 5.10)
// m: a centre of mass deeper than this inside its task's region leaves the levels below free;
// nearer the edge the task holds it where it is, so that it does not chatter across the edge
constexpr double kRegionBand = 0.002;
constexpr double kPrioritySlack = 1e-10;    // growth a lower level may cause in a level above
// A level of linear tasks (rest pose, joint values) that has slowed down (kSlowIterations) under
// levels all within tolerance restores them to within this of their values, not kPrioritySlack:
// its own model is exact, so what its steps do to the levels above is all the curvature it meets,
// and a trial left with that drift is pulled back by the level above next iteration, a cycle in
// which the rest pose gains 1e-9 and loses it again. Only once slow: the extra sweeps cost a hand
// step 15 %. Not under a level left with an error (a hand out of reach): the stacked Gauss–Newton
// sweeps of the restoration do not keep the priorities among the levels above, and pulling them
// that tight trades the pinned feet against the hand's residual, which sends the rest pose's trial
// from 1.318 to 1.517 on the kid at any step length, so that the rest pose stops where a fresh
// solve still lowers it
constexpr double kRestorationSlack = 1e-13;
constexpr int kHalvings = 10;               // step-size control: α down to 2⁻¹⁰
constexpr int kRestorationSweeps = 2;
// a level of linear tasks slow for this many iterations in a row creeps along the curved manifold
// of the levels above: its restoration gets kSlowRestorationSweeps Gauss–Newton sweeps to get its
// long steps back onto it, and under levels all within tolerance it takes Newton's step, whose
// Hessian holds that curvature (not earlier: both cost a 1 cm hand step of the kid 60 %)
constexpr int kCreepIterations = 10;
constexpr int kSlowRestorationSweeps = 8;
// an iteration that lowers no level's residual by more than this fraction does not count as
// progress for the settling test
constexpr double kNetReduction = 1e-9;
// A trial that lowers its own level by less than a relative kNetReduction buys no loss elsewhere:
// - a level of linear tasks (whose own model is exact, so that what it gains so little of is
//   bought with the curvature of the levels above) none in a level above beyond rounding
//   (kRoundingRise, where kPrioritySlack would allow 1e-10): else the rest pose under a reached
//   hand gains 1e-12 of itself by letting the pinned foot slip 2e-14 m, in steps of 8e-7 rad that a
//   solve started where the last one stopped takes again;
// - a level left with an error under levels within tolerance none in a level below (beyond
//   kNetReduction of it): else a hand out of reach whose Newton step gains 1e-10 of itself raises
//   the rest pose by 1.7e-5, which the rest pose wins back over the next three iterations, in a
//   cycle that spends the budget.
// And a level left with an error under levels within tolerance whose trial lowers it by less than
// kNoiseTrade of the tolerance buys no loss beyond rounding in a level above either, nonlinear or
// not: the kid's hand 4.7 cm out of reach (target 1366 of bench_reach 3000) took a step that won
// 4.4e-13 m of itself while moving 1e-4 rad along its flat optimum, raising the centre of mass by
// 1.3e-11 m, whose correction the next iteration raised the hand by 1.8e-11 m; a solve started
// where it stopped did the same again. A nonlinear level's trial is first restored that tightly
// (a level of linear tasks restored so is kept for gains of 1e-12 it then wins: 73 solves of
// 9000 moved again when started afresh).
// Not a nonlinear level's gains on its own: an arm stretching toward a target out of reach gains
// less than 1e-9 of its residual an iteration while its finger is still 2e-5 m from the optimum.
// But no level keeps a trial whose realised gain is rounding (below kNoiseGain of ½‖e‖², the
// threshold its first-order model had to pass): a hand left 22 mm short of a target at the
// body's midline took such steps of 2.4e-7 rad when started again where its solve had stopped
constexpr double kRoundingRise = 1e-15;
// a trial step of a level left with an error under levels all within tolerance, whose first-order
// reduction of the level's residual is below this fraction of the tolerance (5e-10 m at 1e-6 m),
// is not taken when it raises a level below (a level above left with an error keeps every step:
// skipping one there changed the levels between it and the one below by 8e-8): a level out of
// reach on a flat optimum, whose Newton step runs long along the flat directions, would otherwise
// undo the rest pose's step every iteration to win 1e-11 of itself. Nor is a trial whose realised
// reduction is below it (5e-10 m): the line search goes on halving it, and stops once the first-order
// gain of the shortened step is below it too. A hand 5.7 mm out of reach whose first-order model
// promised 6e-10 m won 3e-11 m back of what the feet's and the centre of mass's corrections had cost
// it, and moved the rest pose 3e-5 rad either way, in a cycle that spent the budget. A level held
// this way is nudged (the singular-seed escape) in that iteration: at the stretched legs of the zero
// pose, the hands of a crouch gain that little while leaving a saddle, and the nudge finds the way out
constexpr double kNoiseTrade = 5e-4;
// A level left with an error under levels all within tolerance (a hand out of reach under pinned
// feet and a balanced centre of mass) whose own step is refused stands at its optimum: a minimum
// where its error is orthogonal to the range of its Jacobian, so that the restoration's
// Gauss–Newton step for it is nil and nothing wins back what a trial of a level below costs it at
// second order. Such a trial may raise it by no more than this (rounding) over the least value it
// has had since a level above it last gained (by kNoiseTrade of the tolerance). With
// kPrioritySlack instead, the kid's rest pose gained 3.3e-7 an iteration for 2.1e-10 m of its
// hand, which the hand's next step won back for 9e-6 of the rest pose, a cycle that spent the
// budget (target 1684 of bench_reach 3000). Not while the level still gains: held from its first
// step on, 5 of the kid's first 1000 targets within reach were left up to 2.5 cm short
constexpr double kHeldOptimumRise = 1e-14;
constexpr double kNoiseFloor = 1e-12;       // a residual this small is rounding: no step is tried
// settling: short of convergence, the solve stops only after kQuietIterations iterations in a row
// of which none moved a joint by more than kQuietMotion (rad or m), so that what it returns is a
// fixed point of the iteration: the last ten iterations moved it by less than 1e-9
constexpr int kQuietIterations = 10;
constexpr double kQuietMotion = 1e-10;
// a step whose first-order gain is below this fraction of ½‖e‖² is not tried: a relative
// tolerance on the decrease (far below MINPACK's default of 1.5e-8), under which the line search
// would only measure rounding
constexpr double kNoiseGain = 1e-12;
// the Newton step with a finite-difference Hessian of the level's Lagrangian is kept for robots up
// to this many degrees of freedom (one kinematics pass per joint and step)
constexpr int kNewtonMaxDof = 80;
// rad or m: a joint this near its limit is on it (held there, and left out of the ratio test of
// Newton's step): a step shortened onto a limit, then restored onto the levels above, may stop
// 4e-8 short of it, and the next Newton step would be shortened to nothing
constexpr double kLimitSnap = 1e-6;
// a level whose residual fell by less than this fraction in kSlowIterations iterations in a row
// converges linearly (a singular or out-of-reach optimum): it switches to the Newton step
constexpr double kSlowReduction = 0.1;
constexpr int kSlowIterations = 3;
// a level that has taken Newton's steps for kNewtonRun iterations in a row and lowered its
// residual by less than a relative kNewtonRunReduction over them goes back to Gauss–Newton, as a
// solve started afresh where it stands would: on iCub's hand 1.8 m out of reach, Newton's μ
// settles into a cycle of a full step and one the line search cuts to 2⁻¹⁰ (0.006 m gained in
// 200 iterations), where a fresh start's Gauss–Newton steps take it to its optimum in 20
constexpr int kNewtonRun = 20;
constexpr double kNewtonRunReduction = 1e-3;
// a run of Newton's steps this long that converges linearly is offered their extrapolation (not
// earlier: from the fifth iteration on, Wolfgang's hand 1.9 m out of reach stops where a fresh
// start still moves it 1.2e-4 rad)
constexpr int kNewtonBoostRun = 10;

// Scale. The dense decompositions of a level with r rows over n degrees of freedom cost about
// r n min(r, n) multiply-adds and r n doubles: a rest pose over thousands of joints needs
// gigabytes and minutes for one step. Before anything is allocated, the workspace and one pass of
// every level are estimated; a stack whose workspace exceeds kWorkspaceLimitBytes is refused
// (docs/limits.md), and under a finite time budget no pass is started that would not end before
// the deadline: the solve then returns its last accepted configuration, the budget spent.
constexpr double kWorkspaceLimitBytes = 2.0 * 1024.0 * 1024.0 * 1024.0;
// a quarter of the rate tests/bench/bench_solver_scale measures for a rest pose over 400–800
// joints on one core of a 2-core machine (about 5e7 a millisecond): the estimate errs towards
// stopping early on a busy machine
constexpr double kMultiplyAddsPerMs = 1.2e7;
constexpr double kTimedPassCost = 1.0e6; // passes cheaper than this (under 0.1 ms) are not timed one by one

// multiply-adds of the QR-preconditioned one-sided Jacobi SVD of a rows × cols matrix: the QR,
// then the sweeps over the square factor. A rest pose's J N has orthonormal columns, its R is
// nearly diagonal and one light sweep ends it; a dense level of a few dozen rows is cheap anyway.
double svdCost(double rows, double cols)
{
    const double small = std::min(rows, cols), large = std::max(rows, cols);
    return 2.0 * large * small * small + 4.0 * small * small * small;
}

// one-sided Jacobi SVD after a column-pivoting Householder QR (the R factor is square): accurate
// to rounding in every singular value, where the eigendecomposition of (J N)(J N)ᵀ squares the
// condition number
using Svd = Eigen::JacobiSVD<Eigen::MatrixXd>;

Error taskError(const Task& task, const std::string& reason)
{
    return Error{"", "task '" + task.id + "'", reason};
}

bool validLink(const Model& model, int link) { return link >= 0 && link < model.linkCount(); }

// rejects what must never reach the solver: NaN/inf, unknown links and joints, bad sizes
std::optional<Error> validate(const Model& model, const Task& task)
{
    if (!std::isfinite(task.weight) || task.weight <= 0.0)
        return taskError(task, "weight must be finite and positive");
    if (task.kind != TaskKind::LoopClosure && task.level < 1)
        return taskError(task, "level must be 1 or more (loop closures come before level 1)");
    auto needLink = [&](int link, const char* what) -> std::optional<Error> {
        if (!validLink(model, link))
            return taskError(task, std::string("unknown ") + what + " link index " + std::to_string(link));
        return std::nullopt;
    };
    if (auto error = needLink(task.base, "base"))
        return error;
    auto selectionOk = [](const AxisSelection& s) { return s.frame.allFinite(); };
    if (!selectionOk(task.linearAxes) || !selectionOk(task.angularAxes))
        return taskError(task, "axis selection frame is not finite");
    if (task.oneSided && (task.kind != TaskKind::Position || task.linearAxes.count() != 1))
        return taskError(task, "a one-sided task is a position task with one controlled axis");
    if (auto reason = behaviourOf(task.kind).validate(model, task))
        return taskError(task, *reason);
    return std::nullopt;
}

} // namespace

struct Solver::Workspace {
    explicit Workspace(const Model& model) : kin(model), n(model.dofCount())
    {
        autoLoops = loopClosureTasks(model, Eigen::VectorXd::Zero(n));
        for (auto* v : {&q, &qTrial, &qStart, &dq, &dqRestore, &d, &x, &xh, &v, &scaleBase, &scaleCur, &stepScale, &held, &multiplierScale, &lower, &upper})
            v->resize(n);
    }

    struct Item {
        const Task* task = nullptr;
        int key = 0;       // 0 for loop closures, else the task's level
        int order = 0;     // index in the report (auto loops first, then stack order)
        int group = 0;
        int row = 0;
        int dim = 0;
        double sqrtWeight = 1.0;
        double residual = 0.0;
        // a centre of mass well inside its region, a one-sided point on its free side: the task
        // asks nothing and its rows are zero, so it does not hold the levels below (an
        // inequality, active near and beyond its edge)
        bool free = false;
    };
    struct Group {
        int key = 0;
        int row0 = 0; // rows of all levels above
        int rows = 0;
        double residual = 0.0; // ‖weighted error‖ of the level
        double ref = 0.0;      // residual after the level's own step in this iteration
        double start = 0.0;    // residual when the iteration began
        double least = 0.0;       // least residual after the level's own step since a level above last gained
        bool stationary = false;  // the level's own step in this iteration was refused or not worth trying
        double atTrial = 0.0;  // residual when a level above began its trial steps
        int rank = 0;
        double trace = 0.0;
        double lastPredicted = 0.0; // task-space motion the previous iteration's full step promised
        double predicted = 0.0; // task-space motion the last computed step promises
        Eigen::VectorXd lastStep; // the level's step in the previous iteration
        bool analysed = false;
        bool escaped = false;     // the singular-seed escape was tried in this solve
        Eigen::MatrixXd gram, jkct, gbt, a;
        Eigen::LLT<Eigen::MatrixXd> llt;
        Svd svd; // of J N (r × n)
        Eigen::VectorXd eprime, y, z, u, comp, compSolved, tmp;
        // the free subspace, used when it has fewer dimensions than the level has rows
        int nullity = 0;              // n − m when the level is solved in the nullspace basis, else 0
        bool reducedLast = false;     // the last step was taken in the nullspace basis
        Eigen::HouseholderQR<Eigen::MatrixXd> qr; // Ĵᵀ = Q R; Q's last `nullity` columns span the nullspace
        Eigen::MatrixXd linv;         // L⁻¹ of ĴĴᵀ + εI = L Lᵀ: bounds the damped projector's residue
        Eigen::MatrixXd basis;        // F (n × nullity): orthonormal basis of the nullspace of Ĵ
        Eigen::MatrixXd af;           // J F (r × nullity)
        Svd svdFree; // of J F
        Eigen::VectorXd tf, cf, work; // nullity
        double passCost = 0.0; // multiply-adds of one pass of levelStep
        // Newton's step for a level that converges linearly: the Hessian H of its Lagrangian
        // ½‖e‖² + λᵀc (c the levels above, λ their multipliers) by finite differences of the
        // gradient, and the Levenberg–Marquardt damping μ of the step, adapted to the ratio of
        // realised to predicted reduction (Nielsen 1999)
        bool newtonAllowed = false;   // allocated: the robot is small enough
        bool newtonOn = false;        // the level converges slowly: its steps use H
        int slow = 0;                 // iterations in a row with less than kSlowReduction
        int newtonRun = 0;            // iterations in a row with Newton's steps
        double runStart = 0.0;        // the residual when they began
        bool usedNewton = false;      // the last step came from Newton's model
        double mu = 0.0, nu = 2.0;
        double modelGain = 0.0;       // reduction of ½‖e‖² the model promises for the full step
        Eigen::MatrixXd hessian, nproj, hess, hessTmp, cinv;
        Eigen::LLT<Eigen::MatrixXd> hllt;
        Eigen::VectorXd grad0, gradI, lam, bvec, hz;

        static int nullityOf(int m, int r, int n) { return m > 0 && n - m > 0 && n - m < r ? n - m : 0; }

        // the multiply-adds of one pass of levelStep and the doubles allocate() reserves
        static void estimate(double m, double r, double n, double& cost, double& doubles)
        {
            const double nullity = nullityOf(int(m), int(r), int(n));
            const double p = std::min(r, n);
            cost = m * m * n + 2.0 * r * m * n + svdCost(r, n);
            doubles = m * m + 2.0 * r * m + r * n + (r * n + r * p + n * p + p * p);
            if (nullity > 0) {
                const double pf = std::min(r, nullity);
                cost = std::max(cost, m * m * n + n * nullity * m + r * n * nullity + svdCost(r, nullity));
                doubles += n * m + n * nullity + r * nullity + (r * nullity + r * pf + nullity * pf + pf * pf);
            }
        }

        void allocate(int m, int r, int n)
        {
            gram.resize(m, m);
            llt = Eigen::LLT<Eigen::MatrixXd>(m);
            jkct.resize(r, m);
            gbt.resize(m, r);
            a.resize(r, n);
            svd = Svd(r, n, Eigen::ComputeThinU | Eigen::ComputeThinV);
            for (auto* vec : {&eprime, &y, &z, &u})
                vec->resize(r);
            for (auto* vec : {&comp, &compSolved, &tmp})
                vec->resize(m);
            lastStep = Eigen::VectorXd::Zero(n);
            nullity = nullityOf(m, r, n);
            if (nullity > 0) {
                qr = Eigen::HouseholderQR<Eigen::MatrixXd>(n, m);
                linv.resize(m, m);
                basis.resize(n, nullity);
                af.resize(r, nullity);
                svdFree = Svd(r, nullity, Eigen::ComputeThinU | Eigen::ComputeThinV);
                for (auto* vec : {&tf, &cf, &work})
                    vec->resize(nullity);
            }
            newtonAllowed = n <= kNewtonMaxDof;
            if (newtonAllowed) {
                for (auto* mat : {&hessian, &nproj, &hess, &hessTmp})
                    mat->resize(n, n);
                cinv.resize(m, n);
                hllt = Eigen::LLT<Eigen::MatrixXd>(n);
                for (auto* vec : {&grad0, &gradI, &bvec, &hz})
                    vec->resize(n);
                lam.resize(m);
            }
        }

        void resetNewton()
        {
            newtonRun = 0;
            newtonOn = false;
            slow = 0;
            usedNewton = false;
            mu = 0.0;
            nu = 2.0;
        }
    };

    KinematicsData kin;
    int n;
    std::vector<Task> autoLoops;
    std::vector<Item> items;
    std::vector<Group> groups;
    std::vector<int> shape, shapeScratch; // (key, dim) per item: re-allocate only when it changes
    int totalRows = 0;
    int jacobiansValid = -1; // levels whose Jacobians are computed at the current kinematics
    Eigen::MatrixXd jraw, js;
    Eigen::VectorXd e;
    Eigen::VectorXd q, qTrial, qStart, dq, dqRestore, d, x, xh, v, scaleBase, scaleCur, lower, upper;
    // the joint scaling of the level's last step (0 where it was clamped or held), and the joints
    // a level above held on a limit in this iteration (1), which the levels below leave there
    Eigen::VectorXd stepScale, held;
    double tolerance = 1e-6; // the solve's SolverOptions::tolerance
    Eigen::VectorXd multiplierScale; // the joints the Lagrangian's multipliers are fitted on (1)
    // the time budget: no costly pass starts that would not end before the deadline
    bool timed = false;
    std::chrono::steady_clock::time_point deadline;
    bool outOfTime = false;
    const std::function<void(const KinematicsData&)>* beforeTasks = nullptr; // SolverOptions::beforeTasks of the solve
    bool gaussNewtonOnly = false; // levelStep leaves Newton's model out
    bool projectedNewton = false; // levelStep's Newton step is projected onto the limits, not clamped
    std::string overrun; // what did not fit in the budget, for the result's note

    bool passFits(const Group& g)
    {
        if (!timed || g.passCost < kTimedPassCost)
            return true;
        const auto needed = std::chrono::duration<double, std::milli>(g.passCost / kMultiplyAddsPerMs);
        if (std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(needed) <= deadline)
            return true;
        outOfTime = true;
        overrun = "a step of the level with " + std::to_string(g.rows) + " rows over " + std::to_string(n) +
                  " degrees of freedom takes about " + std::to_string(int(std::ceil(needed.count()))) +
                  " ms, more than what is left of the time budget";
        return false;
    }

    void evaluate(const Model& model, const Eigen::VectorXd& config, int lastGroup);
    void jacobians(const Model& model, int lastGroup);
    bool levelStep(int k, const Eigen::VectorXd& config, Eigen::VectorXd& step);
    void lagrangianGradient(int k, Eigen::VectorXd& out);
    void lagrangianHessian(const Model& model, int k, int lastGroup);
    void newtonStep(Group& g, const Eigen::Ref<const Eigen::MatrixXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& jk);
    bool freeSubspace(Group& g, const Eigen::Ref<const Eigen::MatrixXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& jk);
    bool higherLevelsWorse(int k, double slack = kPrioritySlack) const;
    bool heldOptimumRaised(int k) const;
    bool levelHasError(int k, double tolerance) const;
    bool aboveMet(int k, double tolerance) const; // k > 0 and every level above k within tolerance
    bool lowerLevelsWorse(int k, int lastGroup) const; // a level below k above its value at the trial's start
    // whether level k has a task whose error is not linear in the joints (Gauss–Newton is exact
    // for a rest pose or a joint value)
    bool nonlinearLevel(int k) const
    {
        for (const Item& item : items)
            if (item.group == k && item.task->kind != TaskKind::Posture && item.task->kind != TaskKind::JointValue)
                return true;
        return false;
    }
    bool rankDeficient(int k) const;
    bool escape(const Model& model, int k, int lastGroup);
    bool higherLevelImproved(int k) const;
    void restore(const Model& model, int k, int lastGroup, int sweepsWanted = 0, double slackWanted = 0.0);
    void clampInto(Eigen::VectorXd& config) const { config = config.cwiseMax(lower).cwiseMin(upper); }
    // whether joint i at `value` is on a limit (within kLimitSnap), and on one that a motion in
    // the sign of `direction` pushes it beyond
    bool onLimit(int i, double value) const { return value <= lower[i] + kLimitSnap || value >= upper[i] - kLimitSnap; }
    bool pushedBeyond(int i, double value, double direction) const
    {
        return (value >= upper[i] - kLimitSnap && direction > 0.0) || (value <= lower[i] + kLimitSnap && direction < 0.0);
    }
};

// forward kinematics at `config`, then the errors and residuals of the levels 0..lastGroup
void Solver::Workspace::evaluate(const Model& model, const Eigen::VectorXd& config, int lastGroup)
{
    forwardKinematics(model, kin, config);
    if (beforeTasks && *beforeTasks)
        (*beforeTasks)(kin);
    jacobiansValid = -1;
    for (Item& item : items) {
        if (item.group > lastGroup)
            break;
        auto segment = e.segment(item.row, item.dim);
        double depth = 0.0;
        taskError(model, kin, *item.task, segment, &depth);
        item.free = (!item.task->region.empty() && depth > kRegionBand) || (item.task->oneSided && depth > 0.0);
        item.residual = segment.norm();
        segment *= item.sqrtWeight;
        if (item.task->kind == TaskKind::Posture && item.task->restWeights.size() == n)
            for (int r = 0; r < n; ++r)
                segment[r] *= std::sqrt(item.task->restWeights[r]); // Σ wᵢ (qᵢ − restᵢ)²
    }
    for (int g = 0; g <= lastGroup; ++g)
        groups[g].residual = e.segment(groups[g].row0, groups[g].rows).norm();
}

// listing 5.2: the Jacobians of the levels 0..lastGroup at the current kinematics
void Solver::Workspace::jacobians(const Model& model, int lastGroup)
{
    for (const Item& item : items) {
        if (item.group > lastGroup)
            break;
        if (item.group <= jacobiansValid)
            continue; // already computed at this configuration
        auto block = jraw.middleRows(item.row, item.dim);
        if (item.free) {
            block.setZero();
            continue;
        }
        taskJacobian(model, kin, *item.task, block);
        block *= item.sqrtWeight;
        if (item.task->kind == TaskKind::Posture && item.task->restWeights.size() == n)
            for (int r = 0; r < n; ++r)
                block.row(r) *= std::sqrt(item.task->restWeights[r]);
    }
    jacobiansValid = std::max(jacobiansValid, lastGroup);
}

bool Solver::Workspace::higherLevelsWorse(int k, double slack) const
{
    for (int j = 0; j < k; ++j)
        if (groups[j].residual > groups[j].ref + slack)
            return true;
    return false;
}

// Whether a trial of level k raised a level above it held at its optimum (kHeldOptimumRise): the
// first level left with an error under levels all within tolerance, once its own step in this
// iteration was refused or not worth trying.
bool Solver::Workspace::heldOptimumRaised(int k) const
{
    for (int j = 0; j < k; ++j)
        if (levelHasError(j, tolerance) && aboveMet(j, tolerance))
            return groups[j].stationary && groups[j].residual > std::min(groups[j].ref, groups[j].least) + kHeldOptimumRise;
    return false;
}

bool Solver::Workspace::lowerLevelsWorse(int k, int lastGroup) const
{
    for (int j = k + 1; j <= lastGroup; ++j)
        if (groups[j].residual > groups[j].atTrial * (1.0 + kNetReduction) + kNoiseFloor)
            return true;
    return false;
}

bool Solver::Workspace::aboveMet(int k, double tolerance) const
{
    if (k == 0)
        return false;
    for (int j = 0; j < k; ++j)
        if (levelHasError(j, tolerance))
            return false;
    return true;
}

bool Solver::Workspace::levelHasError(int k, double tolerance) const
{
    for (const Item& item : items)
        if (item.group == k && item.residual > tolerance)
            return true;
    return false;
}

// Whether level k's J N, at its last step, has fewer independent directions than both its rows
// and the joints the levels above leave free.
bool Solver::Workspace::rankDeficient(int k) const
{
    int free = 0;
    for (int i = 0; i < n; ++i)
        free += scaleBase[i] != 0.0 ? 1 : 0;
    for (int j = 0; j < k; ++j)
        free -= groups[j].rank;
    return groups[k].rank < std::min(groups[k].rows, free);
}

// Escape from a singular stall of level k: the fixed direction s (sᵢ = cos(1 + 2.3 i)) projected
// into the nullspace of the levels above (N³, eq. 5.9) and off the directions level k sees
// (σ² > λ₀), scaled to 0.05 rad (or m) at most, tried both ways; each trial is restored onto the
// levels above (kSlowRestorationSweeps sweeps: the second-order drift of a 0.05 rad nudge left
// the kid's pinned foot 3.5e-9 m off after two) and kept when none of them is worse and level k
// falls by more than a relative 1e-9 and by kNoiseTrade of the tolerance (a nudge that gained the
// kid's hand out of reach 2.6e-11 m for 3.5e-11 m of its pinned foot was undone by the next
// iteration's restoration, and a solve started where it stopped took it again: 8.8e-8 rad, both
// levels a little worse). Needs levelStep(k) at the current q.
bool Solver::Workspace::escape(const Model& model, int k, int lastGroup)
{
    Group& g = groups[k];
    const int m = g.row0;
    for (int i = 0; i < n; ++i)
        v[i] = scaleCur[i] != 0.0 ? std::cos(1.0 + 2.3 * i) : 0.0;
    const auto c = js.topRows(m);
    if (m > 0)
        for (int power = 0; power < 3; ++power) {
            g.tmp.noalias() = c * v;
            g.compSolved = g.llt.solve(g.tmp);
            v.noalias() -= c.transpose() * g.compSolved;
        }
    // off the directions the level sees: the right singular vectors with σ² > λ₀
    const bool reduced = g.reducedLast;
    if (reduced) {
        g.work.noalias() = g.basis.transpose() * v;
        for (int i = 0; i < g.nullity; ++i) {
            const double s = g.svdFree.singularValues()[i];
            if (s * s > kBaseDamping)
                g.work -= g.svdFree.matrixV().col(i) * g.svdFree.matrixV().col(i).dot(g.work);
        }
        v.noalias() = g.basis * g.work;
    } else {
        const auto& sv = g.svd.singularValues();
        for (Eigen::Index i = 0; i < sv.size(); ++i)
            if (sv[i] * sv[i] > kBaseDamping)
                v -= g.svd.matrixV().col(i) * g.svd.matrixV().col(i).dot(v);
    }
    x = scaleCur.cwiseProduct(v);
    const double size = x.lpNorm<Eigen::Infinity>();
    if (!(size > 1e-12))
        return false;
    x *= 0.05 / size;
    const double before = g.residual;
    double best = before - std::max(1e-9 * before, kNoiseTrade * tolerance);
    bool found = false;
    for (const double sign : {1.0, -1.0}) {
        qTrial = q + sign * x;
        clampInto(qTrial);
        evaluate(model, qTrial, lastGroup);
        if (k > 0)
            restore(model, k, lastGroup, kSlowRestorationSweeps);
        if (!higherLevelsWorse(k) && g.residual < best) {
            best = g.residual;
            dqRestore = qTrial;
            found = true;
        }
    }
    if (found)
        q = dqRestore;
    evaluate(model, q, lastGroup);
    return found;
}

// Whether the restoration took a level above k well past its own step (at least halving its
// residual): a trial that leaves no level above worse is then lexicographically better even when
// level k itself loses.
bool Solver::Workspace::higherLevelImproved(int k) const
{
    for (int j = 0; j < k; ++j)
        if (groups[j].residual < groups[j].ref - kPrioritySlack && groups[j].residual <= 0.5 * groups[j].ref)
            return true;
    return false;
}

// Restoration after a trial step of level k: Gauss–Newton steps of all levels above stacked,
// (Ĵᵀ(ĴĴᵀ + λI)⁻¹ ê with λ = ½‖ê‖² + ε), joints at their limits held, until none is worse
// than after its own step by more than kPrioritySlack (kRestorationSlack when level k has only
// linear tasks and has slowed down under levels within tolerance). Second-order drift is small,
// so one or two steps suffice (kSlowRestorationSweeps for a level of linear tasks that creeps,
// or as many as `sweepsWanted` when given).
void Solver::Workspace::restore(const Model& model, int k, int lastGroup, int sweepsWanted, double slackWanted)
{
    Group& g = groups[k];
    const int m = g.row0;
    const double slack = slackWanted > 0.0                                                                ? slackWanted
                         : nonlinearLevel(k) || g.slow < kSlowIterations || !aboveMet(k, tolerance) ? kPrioritySlack
                                                                                                      : kRestorationSlack;
    const int sweeps = sweepsWanted > 0 ? sweepsWanted : slack == kRestorationSlack && g.slow >= kCreepIterations ? kSlowRestorationSweeps : kRestorationSweeps;
    for (int sweep = 0; sweep < sweeps && higherLevelsWorse(k, slack); ++sweep) {
        jacobians(model, k - 1);
        for (int i = 0; i < n; ++i)
            scaleCur[i] = onLimit(i, qTrial[i]) ? 0.0 : scaleBase[i];
        js.topRows(m).noalias() = jraw.topRows(m) * scaleCur.asDiagonal();
        const auto c = js.topRows(m);
        g.gram.noalias() = c * c.transpose();
        const auto errors = e.head(m);
        g.gram.diagonal().array() += 0.5 * errors.squaredNorm() + kNullspaceDamping;
        g.llt.compute(g.gram);
        g.compSolved = g.llt.solve(errors);
        x.noalias() = c.transpose() * g.compSolved;
        qTrial += scaleCur.cwiseProduct(x);
        clampInto(qTrial);
        evaluate(model, qTrial, lastGroup);
    }
}

// ∇L = −Jᵀe + Cᵀλ of level k at the current kinematics (Jacobians of the levels 0..k computed),
// with the multipliers g.lam of the levels above held fixed
void Solver::Workspace::lagrangianGradient(int k, Eigen::VectorXd& out)
{
    Group& g = groups[k];
    const int m = g.row0, r = g.rows;
    out.noalias() = jraw.middleRows(m, r).transpose() * e.segment(m, r);
    out = -out;
    if (m > 0)
        out.noalias() += jraw.topRows(m).transpose() * g.lam;
}

// Level k's Lagrangian Hessian at q by forward differences of its gradient, one joint at a time
// (h = 1e-6 rad or m), symmetrised; the multipliers λ = (C Cᵀ + εI)⁻¹ C Jᵀ e at q. Leaves the
// kinematics, errors and Jacobians of the levels 0..k at q as they were.
void Solver::Workspace::lagrangianHessian(const Model& model, int k, int lastGroup)
{
    Group& g = groups[k];
    const int m = g.row0, r = g.rows;
    constexpr double h = 1e-6;
    if (m > 0) {
        // the multipliers balance the gradient on the joints free to move: a joint locked, held
        // by a level above, or on a limit that the gradient pushes it beyond has its own bound's
        // multiplier, and counting its gradient here would bend the Hessian's constraint term
        // (Newton's steps then converge only linearly)
        g.hz.noalias() = jraw.middleRows(m, r).transpose() * e.segment(m, r);
        for (int i = 0; i < n; ++i)
            multiplierScale[i] = scaleBase[i] == 0.0 || pushedBeyond(i, q[i], g.hz[i]) || (held[i] != 0.0 && onLimit(i, q[i])) ? 0.0 : 1.0;
        js.topRows(m).noalias() = jraw.topRows(m) * multiplierScale.asDiagonal();
        const auto c = js.topRows(m);
        g.gram.noalias() = c * c.transpose();
        g.gram.diagonal().array() += kNullspaceDamping;
        g.llt.compute(g.gram);
        g.lam.noalias() = c * g.hz;
        g.llt.solveInPlace(g.lam);
    }
    lagrangianGradient(k, g.grad0);
    g.hessian.setZero();
    for (int i = 0; i < n; ++i) {
        if (scaleBase[i] == 0.0)
            continue;
        qTrial = q;
        const double step = qTrial[i] + h <= upper[i] ? h : -h;
        qTrial[i] += step;
        evaluate(model, qTrial, k);
        jacobians(model, k);
        lagrangianGradient(k, g.gradI);
        g.hessian.col(i) = (g.gradI - g.grad0) / step;
    }
    g.hess = g.hessian.transpose();
    g.hessian = 0.5 * (g.hessian + g.hess);
    evaluate(model, q, lastGroup);
    jacobians(model, k);
}

// Newton's step of the level in the nullspace of the levels above:
// (N D H D N + μ I) v = N Jᵀ e, D the joint scaling (zero for locked and clamped joints), μ raised
// until the matrix is positive definite. Replaces the Gauss–Newton step in v and records the
// reduction of ½‖e‖² the model promises. Needs g.llt of C Cᵀ + εI when there are levels above.
void Solver::Workspace::newtonStep(Group& g, const Eigen::Ref<const Eigen::MatrixXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& jk)
{
    const int m = int(c.rows());
    g.nproj.setIdentity();
    if (m > 0) {
        g.cinv = g.llt.solve(c);
        g.nproj.noalias() -= c.transpose() * g.cinv;
    }
    g.hessTmp.noalias() = scaleCur.asDiagonal() * g.hessian * scaleCur.asDiagonal();
    g.hess.noalias() = g.hessTmp * g.nproj;
    g.hessTmp.noalias() = g.nproj * g.hess; // N M N
    g.bvec.noalias() = jk.transpose() * g.eprime;
    g.hz.noalias() = g.nproj * g.bvec;
    if (g.mu == 0.0)
        g.mu = 1e-3 * g.hessTmp.diagonal().cwiseAbs().maxCoeff() + 1e-12; // Nielsen's τ = 1e-3
    double mu = g.mu;
    for (int attempt = 0; attempt < 80; ++attempt) {
        g.hess = g.hessTmp;
        g.hess.diagonal().array() += mu;
        g.hllt.compute(g.hess);
        if (g.hllt.info() == Eigen::Success)
            break;
        mu = std::max(4.0 * mu, 1e-12);
    }
    v = g.hz;
    g.hllt.solveInPlace(v);
    g.bvec.noalias() = g.hessTmp * v;
    g.modelGain = g.hz.dot(v) - 0.5 * v.dot(g.bvec);
    g.usedNewton = true;
}

// The orthonormal basis F (n × (n − m)) of the nullspace of the stacked Jacobian Ĵ (m × n) of the
// levels above, from the Householder QR Ĵᵀ = Q R: F is Q's last n − m columns, and
// Qᵀ N Q = diag(ε (R Rᵀ + εI)⁻¹, I), so J N = (J F) Fᵀ + J Q₁ ε (R Rᵀ + εI)⁻¹ Q₁ᵀ (eq. 5.10).
// Returns false when the second term's singular values may reach the base damping λ₀ (levels
// above nearly singular): the level is then decomposed whole. Needs g.llt of ĴĴᵀ + εI.
bool Solver::Workspace::freeSubspace(Group& g, const Eigen::Ref<const Eigen::MatrixXd>& c, const Eigen::Ref<const Eigen::MatrixXd>& jk)
{
    const int m = int(c.rows());
    // ‖ε (R Rᵀ + εI)⁻¹‖₂ = ε ‖(ĴĴᵀ + εI)⁻¹‖₂ ≤ ε ‖L⁻¹‖²_F
    g.linv.setIdentity();
    g.llt.matrixL().solveInPlace(g.linv);
    const double residue = kNullspaceDamping * g.linv.squaredNorm();
    if (!(residue * residue * jk.squaredNorm() <= kBaseDamping))
        return false;
    g.qr.compute(c.transpose());
    // F = Q [0; I], the reflectors applied last to first
    g.basis.setZero();
    g.basis.bottomRows(g.nullity).setIdentity();
    const auto& reflectors = g.qr.matrixQR();
    for (int i = m - 1; i >= 0; --i)
        g.basis.bottomRows(n - i).applyHouseholderOnTheLeft(reflectors.col(i).tail(n - i - 1), g.qr.hCoeffs()[i], g.work.data());
    return true;
}

// The damped least-squares step in the singular basis of J N (eq. 3.24): zᵢ = σᵢ yᵢ / (σᵢ² + λᵢ)
// with yᵢ = uᵢᵀe and λᵢ = ½ yᵢ² + λ₀ (Levenberg–Marquardt damping per singular direction, after
// Sugihara 2011: a step never exceeds 1/√2 along any direction and an unreachable component
// damps itself). Also the level's rank, the trace of its damped range projector (section 3.4) and
// the task-space motion ‖J N Δx‖² the step promises (zero exactly at a stationary point).
namespace {

template <typename Sigma, typename In, typename Out, typename Group>
void dampedStep(const Sigma& sigma, const In& y, Out&& z, Group& g)
{
    const double largest = sigma.size() > 0 ? sigma[0] : 0.0;
    for (Eigen::Index i = 0; i < sigma.size(); ++i) {
        const double s = sigma[i];
        z[i] = 0.0;
        if (!(s > 1e-14 * largest))
            continue; // a direction J does not see: the step along it is 0
        const double sigma2 = s * s;
        const double lambda = 0.5 * y[i] * y[i] + kBaseDamping;
        z[i] = s * y[i] / (sigma2 + lambda);
        g.trace += sigma2 / (sigma2 + lambda);
        g.rank += sigma2 > kBaseDamping ? 1 : 0;
        g.predicted += sigma2 * z[i] * z[i];
    }
}

} // namespace

// The step of level k at `config` (errors and Jacobians of the levels 0..k evaluated there), in
// the nullspace of the levels above, inside the joint limits. Returns whether joints were clamped.
bool Solver::Workspace::levelStep(int k, const Eigen::VectorXd& config, Eigen::VectorXd& step)
{
    Group& g = groups[k];
    const int m = g.row0;
    const int r = g.rows;
    scaleCur = scaleBase;
    // a joint that a level above pushed onto its limit in this iteration stays there: moving it
    // off (while the free joints keep the level above at first order) loses that level at second
    // order, and its next step would put it back, in a zigzag of steps that never settles
    for (int i = 0; i < n; ++i)
        if (held[i] != 0.0 && onLimit(i, config[i]))
            scaleCur[i] = 0.0;
    d.setZero();
    bool clamped = false;
    for (int pass = 0; pass <= n; ++pass) {
        if (!passFits(g))
            return clamped; // the step is not used: the solve stops at its last accepted configuration
        // the thesis's W (eq. 3.5) as a change of variables Δq = W^-½ x; locked columns are zero
        js.topRows(m + r).noalias() = jraw.topRows(m + r) * scaleCur.asDiagonal();
        const auto c = js.topRows(m);
        const auto jk = js.middleRows(m, r);
        g.eprime = e.segment(m, r);
        if (clamped)
            g.eprime.noalias() -= jraw.middleRows(m, r) * d; // the clamped joints' share of this level
        xh.setZero();
        bool reduced = false;
        if (m > 0) {
            // eq. 5.10: the damped nullspace of the stacked Jacobian of all levels above
            g.gram.noalias() = c * c.transpose();
            g.gram.diagonal().array() += kNullspaceDamping;
            g.llt.compute(g.gram);
            reduced = g.nullity > 0 && freeSubspace(g, c, jk);
            g.reducedLast = reduced;
            if (!reduced) {
                // J N = J − (J Ĵᵀ)(ĴĴᵀ + εI)⁻¹ Ĵ
                g.jkct.noalias() = jk * c.transpose();
                g.gbt = g.llt.solve(g.jkct.transpose());
                g.a = jk;
                g.a.noalias() -= g.gbt.transpose() * c;
            }
            if (clamped) {
                // the free joints undo what the clamped joints' motion does to the levels above;
                // the damped inverse leaves ε (C Cᵀ + εI)⁻¹ of it undone (a leak of about ε / σ²
                // into the levels above, 1e-8 of the clamped motion on a humanoid), so the
                // remainder is solved twice more, as the N³ does for the level's own step
                g.comp.noalias() = jraw.topRows(m) * d;
                g.comp = -g.comp;
                g.compSolved = g.llt.solve(g.comp);
                xh.noalias() = c.transpose() * g.compSolved;
                for (int sweep = 0; sweep < 2; ++sweep) {
                    g.tmp.noalias() = c * xh;
                    g.tmp = g.comp - g.tmp;
                    g.compSolved = g.llt.solve(g.tmp);
                    xh.noalias() += c.transpose() * g.compSolved;
                }
                g.eprime.noalias() -= jk * xh;
            }
        } else {
            g.a = jk;
        }
        g.trace = 0.0;
        g.rank = 0;
        g.predicted = 0.0;
        if (reduced) {
            // eq. 3.24 in the free subspace: J N = (J F) Fᵀ, and J F = U Σ Vᵀ
            g.af.noalias() = jk * g.basis;
            g.svdFree.compute(g.af);
            g.tf.noalias() = g.svdFree.matrixU().transpose() * g.eprime; // uᵢᵀe
            dampedStep(g.svdFree.singularValues(), g.tf, g.cf, g);
            g.work.noalias() = g.svdFree.matrixV() * g.cf;
            v.noalias() = g.basis * g.work;
        } else {
            // eq. 3.24: (J N)† = V Σ† Uᵀ from the SVD J N = U Σ Vᵀ
            g.svd.compute(g.a);
            const int p = int(g.svd.singularValues().size());
            g.y.head(p).noalias() = g.svd.matrixU().transpose() * g.eprime;
            dampedStep(g.svd.singularValues(), g.y.head(p), g.z.head(p), g);
            v.noalias() = g.svd.matrixV() * g.z.head(p);
        }
        g.predicted = std::sqrt(g.predicted); // ‖J N Δx‖: the task-space motion this step promises
        g.usedNewton = false;
        if (g.newtonAllowed && g.newtonOn && !gaussNewtonOnly)
            newtonStep(g, c, jk);
        if (m > 0) {
            // eq. 5.9: N³ keeps (J N)† bounded as N → 0
            for (int power = 0; power < 3; ++power) {
                g.tmp.noalias() = c * v;
                g.compSolved = g.llt.solve(g.tmp);
                v.noalias() -= c.transpose() * g.compSolved;
            }
        }
        x = xh + v;
        step = d + scaleCur.cwiseProduct(x);
        g.analysed = true;

        // Joints on their limit that the step pushes beyond it are held first, alone, and the
        // step solved again: without them the others may no longer overshoot (clamping them too
        // would move joints at a stationary point of the level, where the step of the free joints
        // is zero)
        bool violated = false;
        double ratio = 1.0;
        bool holding = false;
        for (int i = 0; i < n; ++i)
            if (scaleCur[i] != 0.0 && pushedBeyond(i, config[i], step[i])) {
                d[i] = std::clamp(config[i] + step[i], lower[i], upper[i]) - config[i];
                scaleCur[i] = 0.0;
                holding = true;
            }
        if (holding) {
            clamped = true;
            continue;
        }
        // listing 7.2: joints leaving their limits go onto the limit and stay there for this level.
        // Newton's step is instead shortened so that the first of them stops on its limit (the
        // ratio test of active-set methods, Nocedal & Wright 16.5): clamping a step that long
        // moves joints onto their limits by more than the free joints can take back in the levels
        // above (a whole-body Newton step of 3 rad left the pinned foot 1.8 m off per unit step)
        for (int i = 0; i < n; ++i) {
            if (scaleCur[i] == 0.0)
                continue;
            const double target = config[i] + step[i];
            if (target > upper[i] || target < lower[i]) {
                // a joint within kLimitSnap of its limit counts as on it: a step shortened onto a
                // limit may stop a rounding error short of it
                if (g.usedNewton && !onLimit(i, config[i])) {
                    // projected Newton (Bertsekas 1982), when the shortened step is no descent
                    // step: a joint that would overshoot is put onto its limit by the line
                    // search's projection
                    // only Newton's part v is shortened: the compensation x̂ of the clamped joints'
                    // motion d stays whole, or the levels above would be left (1 − ratio) C d off
                    if (!projectedNewton) {
                        const double base = d[i] + scaleCur[i] * xh[i], newton = scaleCur[i] * v[i];
                        const double room = std::clamp(target, lower[i], upper[i]) - config[i] - base;
                        ratio = std::min(ratio, newton != 0.0 && room * newton >= 0.0 ? room / newton : 0.0);
                    }
                    continue;
                }
                d[i] = std::clamp(target, lower[i], upper[i]) - config[i];
                scaleCur[i] = 0.0;
                violated = true;
            }
        }
        if (!violated) {
            if (ratio < 1.0) {
                step = d + scaleCur.cwiseProduct(xh + ratio * v);
                g.modelGain *= ratio * (2.0 - ratio); // the quadratic model along the shortened step
            }
            return clamped;
        }
        clamped = true;
    }
    return clamped;
}

Solver::Solver(std::shared_ptr<const Model> model) : m_model(std::move(model)), m_workspace(std::make_unique<Workspace>(*m_model)) {}
Solver::~Solver() = default;
Solver::Solver(Solver&&) noexcept = default;
Solver& Solver::operator=(Solver&&) noexcept = default;

const Model& Solver::model() const { return *m_model; }

// Validates the stack, the seed and the options, and lays out the workspace for the stack's levels.
std::optional<Error> Solver::prepare(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options, int& lastGroup,
                                     std::string* unaffordable)
{
    const Model& model = *m_model;
    Workspace& w = *m_workspace;
    const int n = model.dofCount();

    // validate at the boundary: nothing non-finite ever reaches the iterations
    if (seed.size() != n)
        return Error{"", "seed", "has " + std::to_string(seed.size()) + " values, the robot " + std::to_string(n) + " degrees of freedom"};
    if (!seed.allFinite())
        return Error{"", "seed", "is not finite"};
    auto sizeOk = [n](Eigen::Index size) { return size == 0 || size == n; };
    if (!sizeOk(options.lowerLimits.size()) || !sizeOk(options.upperLimits.size()) || !sizeOk(options.jointWeights.size()) ||
        !(options.locked.empty() || int(options.locked.size()) == n))
        return Error{"", "options", "limits, weights and locks need one value per degree of freedom"};
    if (!(options.tolerance > 0.0) || options.maxIterations < 0 || std::isnan(options.timeBudgetMs))
        return Error{"", "options", "tolerance must be positive and budgets non-negative"};
    if ((options.lowerLimits.size() && options.lowerLimits.array().isNaN().any()) || (options.upperLimits.size() && options.upperLimits.array().isNaN().any()))
        return Error{"", "options", "joint limits are NaN"};
    if (options.jointWeights.size() && !((options.jointWeights.array() > 0.0).all() && options.jointWeights.allFinite()))
        return Error{"", "options", "joint weights must be finite and positive"};
    for (const Task& task : stack.tasks)
        if (task.enabled)
            if (auto error = validate(model, task))
                return *error;
    w.beforeTasks = &options.beforeTasks;

    // limits: the URDF's, narrowed by the options
    w.lower = model.lowerLimits();
    w.upper = model.upperLimits();
    if (options.lowerLimits.size())
        w.lower = w.lower.cwiseMax(options.lowerLimits);
    if (options.upperLimits.size())
        w.upper = w.upper.cwiseMin(options.upperLimits);
    for (int i = 0; i < n; ++i)
        if (w.lower[i] > w.upper[i])
            return Error{"", "options", "joint '" + model.joints[model.dofJoints[i]].name + "' has an empty range"};
    for (int i = 0; i < n; ++i) {
        const bool locked = (!options.locked.empty() && options.locked[i]) || w.lower[i] == w.upper[i];
        w.scaleBase[i] = locked ? 0.0 : (options.jointWeights.size() ? 1.0 / std::sqrt(options.jointWeights[i]) : 1.0);
    }

    // the active tasks, grouped by priority: loop closures first, then the levels in order
    w.items.clear();
    int order = 0;
    auto hasLoop = [&](const Task& loop) {
        for (const Task& task : stack.tasks)
            if (task.enabled && task.kind == TaskKind::LoopClosure &&
                ((task.link == loop.link && task.otherLink == loop.otherLink) || (task.link == loop.otherLink && task.otherLink == loop.link)))
                return true;
        return false;
    };
    if (options.closeLoops)
        for (const Task& loop : w.autoLoops)
            if (!hasLoop(loop))
                w.items.push_back({&loop, 0, order++, 0, 0, loop.dimension(model), 1.0, 0.0});
    for (const Task& task : stack.tasks) {
        if (!task.enabled)
            continue;
        const int key = task.kind == TaskKind::LoopClosure ? 0 : task.level;
        w.items.push_back({&task, key, order++, 0, 0, task.dimension(model), std::sqrt(task.weight), 0.0});
    }
    std::sort(w.items.begin(), w.items.end(), [](const auto& a, const auto& b) { return a.key != b.key ? a.key < b.key : a.order < b.order; });
    // shape: reallocate the workspace only when the levels' sizes change
    w.shapeScratch.clear();
    for (const auto& item : w.items) {
        w.shapeScratch.push_back(item.key);
        w.shapeScratch.push_back(item.dim);
    }
    const bool reshape = w.shapeScratch != w.shape;
    if (reshape) {
        w.shape = w.shapeScratch;
        w.groups.clear();
    }
    int row = 0;
    int groupCount = 0;
    for (auto& item : w.items) {
        if (item.dim == 0) {
            item.group = groupCount > 0 ? groupCount - 1 : 0;
            item.row = row;
            continue;
        }
        if (groupCount == 0 || (reshape ? w.groups.back().key : w.groups[groupCount - 1].key) != item.key) {
            if (reshape) {
                w.groups.emplace_back();
                w.groups.back().key = item.key;
                w.groups.back().row0 = row;
            }
            ++groupCount;
        }
        item.group = groupCount - 1;
        item.row = row;
        row += item.dim;
        if (reshape)
            w.groups.back().rows += item.dim;
    }
    w.totalRows = row;

    // before anything is allocated: what one pass of each level costs and holds. Under a finite
    // time budget, the levels from the first whose first pass would overrun it are left out (and
    // reported); the workspace of the rest must stay within kWorkspaceLimitBytes
    int kept = groupCount;
    double doubles = 0.0;
    double spentMs = 0.0;
    for (int k = 0; k < groupCount; ++k) {
        Workspace::Group& group = w.groups[k];
        double size = 0.0;
        Workspace::Group::estimate(group.row0, group.rows, n, group.passCost, size);
        spentMs += group.passCost / kMultiplyAddsPerMs;
        if (unaffordable && kept == groupCount && spentMs > options.timeBudgetMs) {
            kept = k;
            const std::string what = group.key == 0 ? std::string("the loop closures") : "level " + std::to_string(group.key);
            *unaffordable = what + " and below are not solved: one step of its " + std::to_string(group.rows) + " rows over " +
                            std::to_string(n) + " degrees of freedom takes about " + std::to_string(std::llround(std::ceil(spentMs))) +
                            " ms with dense decompositions, more than the time budget of " + std::to_string(std::llround(options.timeBudgetMs)) + " ms";
        }
        if (kept == groupCount)
            doubles += size;
    }
    const int keptRows = kept < groupCount ? w.groups[kept].row0 : row;
    doubles += 2.0 * double(keptRows) * n;
    if (8.0 * doubles > kWorkspaceLimitBytes) {
        w.shape.clear();
        w.groups.clear();
        char gigabytes[32];
        std::snprintf(gigabytes, sizeof gigabytes, "%.1f", 8.0 * doubles / 1e9);
        return Error{"", "stack", "the solver would need " + std::string(gigabytes) + " GB for " + std::to_string(row) + " task rows over " +
                                      std::to_string(n) + " degrees of freedom; the limit is 2 GiB (docs/limits.md): set a time budget, or leave the rest pose out"};
    }
    if (kept < groupCount) {
        // the levels left out are never allocated; the next solve lays the workspace out again
        w.shape.clear();
        w.groups.resize(std::size_t(kept));
    }
    if (reshape || kept < groupCount) {
        for (auto& group : w.groups)
            group.allocate(group.row0, group.rows, n);
        w.jraw.resize(keptRows, n);
        w.js.resize(keptRows, n);
        w.e.resize(row);
    }
    lastGroup = kept - 1;
    for (auto& group : w.groups) {
        group.analysed = false;
        group.lastPredicted = 0.0;
        group.escaped = false;
        group.resetNewton();
    }

    return std::nullopt;
}

Result<SolveResult> Solver::solve(const TaskStack& stack, const Eigen::VectorXd& seed, const SolverOptions& options)
{
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    const Model& model = *m_model;
    Workspace& w = *m_workspace;
    int lastGroup = -1;
    std::string leftOut; // levels whose first step cannot fit in the time budget
    if (auto error = prepare(stack, seed, options, lastGroup, &leftOut))
        return *error;
    w.timed = options.timeBudgetMs < 1e12; // beyond thirty years, no deadline
    w.outOfTime = false;
    if (w.timed)
        w.deadline = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(options.timeBudgetMs));

    // warm start from the seed, brought inside the limits
    w.held.setZero();
    w.tolerance = options.tolerance;
    w.q = seed;
    w.clampInto(w.q);

    SolveResult result;
    result.status = SolveStatus::Converged;
    auto allConverged = [&] {
        for (const auto& item : w.items)
            if (item.residual > options.tolerance)
                return false;
        return true;
    };
    if (lastGroup >= 0)
        w.evaluate(model, w.q, lastGroup);
    else
        forwardKinematics(model, w.kin, w.q);

    for (auto& group : w.groups) {
        group.least = std::numeric_limits<double>::infinity();
        group.stationary = false;
    }
    int iterations = 0;
    int quiet = 0;      // iterations in a row that moved no joint by more than kQuietMotion
    bool still = false; // the last iteration moved nothing
    while (lastGroup >= 0) {
        if (allConverged()) {
            result.status = SolveStatus::Converged;
            break;
        }
        const double elapsed = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        if (iterations >= options.maxIterations || elapsed >= options.timeBudgetMs) {
            result.status = SolveStatus::BudgetExhausted;
            break;
        }
        ++iterations;
        w.qStart = w.q;
        w.held.setZero();
        bool limitsActive = false;
        bool stepped = false; // some level had a step worth trying
        bool improving = false;
        int noiseHeld = -1; // the first level whose step the realised-noise rule refused
        for (auto& group : w.groups)
            group.start = group.residual;
        for (int k = 0; k <= lastGroup; ++k) {
            Workspace::Group& group = w.groups[k];
            w.jacobians(model, k);
            const double before = group.residual;
            if (before <= kNoiseFloor) {
                // nothing to do for this level: it only constrains the levels below
                group.ref = group.residual;
                group.least = std::min(group.least, group.ref);
                group.stationary = true;
                group.lastPredicted = 0.0;
                continue;
            }
            if (group.newtonOn)
                w.lagrangianHessian(model, k, lastGroup);
            limitsActive |= w.levelStep(k, w.q, w.dq);
            if (w.outOfTime)
                break;
            const double predicted = group.predicted;
            // a level converging linearly at rate ρ (non-zero residual, curved nullspace) is offered
            // the geometric series' sum first: α = 1 / (1 − ρ)
            // (signed: ρ < 0 when the steps alternate, and then α < 1)
            const double lastSquared = group.lastStep.squaredNorm();
            const double rate = group.lastPredicted > 0.0 && lastSquared > 0.0 ? w.dq.dot(group.lastStep) / lastSquared : 0.0;
            double boost = !group.usedNewton && ((rate > 0.05 && rate < 0.95) || rate < -0.05) ? std::min(1.0 / (1.0 - rate), 8.0) : 1.0;
            // so is a nonlinear level kNewtonBoostRun iterations into a run of Newton's steps
            // whose step shrinks by 0.6–0.8 along the same direction (cosine above 0.95), as
            // Newton's iterates do toward a degenerate minimum (a residual quartic along that
            // direction: each step 2/3 of the one before, their sum 3 steps); iCub's hand 1.6 m
            // out of reach took 263 iterations without
            if (group.usedNewton && rate >= 0.6 && rate <= 0.8 && group.newtonRun >= kNewtonBoostRun && w.nonlinearLevel(k) &&
                w.dq.dot(group.lastStep) > 0.95 * std::sqrt(lastSquared * w.dq.squaredNorm()))
                boost = std::min(1.0 / (1.0 - rate), 5.0);
            // Armijo: a trial must realise a fraction of the decrease its linear model predicts
            group.u.noalias() = w.jraw.middleRows(group.row0, group.rows) * w.dq;
            double modelSlope = w.e.segment(group.row0, group.rows).dot(group.u);
            // when the joint limits' clamping leaves Newton's step no descent step, or one at
            // rounding level, it is projected onto the limits instead, and failing that
            // Gauss–Newton's step is taken; after a Newton step at rounding level (Newton's model
            // says the level is stationary) that step must promise a relative kNetReduction, or a
            // rest pose on a flat stretch of a reached hand's manifold moves 2e-7 rad an iteration
            // for gains of 1e-11 until the budget ends
            const bool newtonAtRest = group.usedNewton && modelSlope > 0.0 && modelSlope <= kNoiseGain * before * before;
            for (bool* fallback : {&w.projectedNewton, &w.gaussNewtonOnly}) {
                if (!group.usedNewton || modelSlope > kNoiseGain * before * before || w.outOfTime)
                    break;
                *fallback = true;
                limitsActive |= w.levelStep(k, w.q, w.dq);
                *fallback = false;
                group.u.noalias() = w.jraw.middleRows(group.row0, group.rows) * w.dq;
                modelSlope = w.e.segment(group.row0, group.rows).dot(group.u);
            }
            if (w.outOfTime)
                break;
            w.stepScale = w.scaleCur;
            const double modelCurvature = group.u.squaredNorm();
            bool accepted = false;
            double alpha = boost;
            // a step whose first-order gain is below kNoiseGain of ½‖e‖²: the level is stationary
            // and is not moved
            const bool worthStep = w.dq.lpNorm<Eigen::Infinity>() > 1e-15 && modelSlope > (newtonAtRest ? kNetReduction : kNoiseGain) * before * before;
            stepped |= worthStep;
            bool negligible = false;
            if (worthStep) {
                for (int j = k + 1; j <= lastGroup; ++j)
                    w.groups[j].atTrial = w.groups[j].residual;
                for (int trial = 0; trial <= kHalvings + 1 && !accepted && !negligible; ++trial) {
                    w.qTrial = w.q + alpha * w.dq;
                    w.clampInto(w.qTrial);
                    w.evaluate(model, w.qTrial, lastGroup);
                    // restoration: large steps drift off the levels above at second order
                    if (k > 0)
                        w.restore(model, k, lastGroup);
                    // lexicographic acceptance: the levels above untouched, and this level no worse
                    // or a level above clearly better
                    const double promised = 2.0 * alpha * modelSlope - alpha * alpha * modelCurvature;
                    const double realised = (before - group.residual) * (before + group.residual);
                    const bool armijo = group.residual <= before && (promised <= 0.0 || realised >= 1e-4 * promised);
                    accepted = !w.higherLevelsWorse(k) && (armijo || w.higherLevelImproved(k));
                    accepted = accepted && !w.heldOptimumRaised(k);
                    // a gain at rounding level buys no loss elsewhere (kNoiseTrade, kNetReduction,
                    // kRoundingRise), and a realised gain below kNoiseGain of ½‖e‖² is no gain
                    if (accepted && !w.higherLevelImproved(k)) {
                        const double noise = kNoiseTrade * options.tolerance;
                        const bool noiseGain = w.aboveMet(k, options.tolerance) && w.levelHasError(k, options.tolerance) && before - group.residual < noise;
                        // what such a gain costs a level above is first restored to rounding
                        // (kRoundingRise), for a nonlinear level: the target of planar3_line
                        // reached from the zero pose stopped 2.3e-5 m short of its optimum, its
                        // last step, 2e-10 m, having left the line 8.7e-11 m off
                        if (noiseGain && w.nonlinearLevel(k) && w.higherLevelsWorse(k, kRoundingRise))
                            w.restore(model, k, lastGroup, kSlowRestorationSweeps, kRoundingRise);
                        const bool littleGain = before - group.residual < kNetReduction * before;
                        const bool tradesBelow = w.aboveMet(k, options.tolerance) && w.levelHasError(k, options.tolerance) && w.lowerLevelsWorse(k, lastGroup);
                        const bool noiseRealised = tradesBelow && noiseGain;
                        negligible = (tradesBelow && (littleGain || modelSlope < noise * before || (noiseRealised && 0.5 * promised < noise * before))) ||
                                     (littleGain && !w.nonlinearLevel(k) && w.higherLevelsWorse(k, kRoundingRise)) ||
                                     (noiseGain && (w.higherLevelsWorse(k, kRoundingRise) || group.residual >= before)) ||
                                     realised < kNoiseGain * before * before;
                        accepted = !negligible && !noiseRealised;
                        if (noiseRealised && noiseHeld < 0)
                            noiseHeld = k;
                    }
                    if (!accepted)
                        alpha = alpha > 1.0 ? 1.0 : 0.5 * alpha;
                }
            }
            if (group.usedNewton && worthStep && !negligible) {
                // Nielsen's update of μ from the ratio of realised to predicted reduction
                const double gain = 0.5 * (before - group.residual) * (before + group.residual);
                const double ratio = group.modelGain > 0.0 ? gain / group.modelGain : 0.0;
                if (accepted && alpha == 1.0 && ratio > 0.0) {
                    group.mu *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * ratio - 1.0, 3));
                    group.nu = 2.0;
                } else {
                    group.mu *= group.nu;
                    group.nu = std::min(2.0 * group.nu, 64.0);
                }
                group.mu = std::clamp(group.mu, 1e-12, 1e12);
            }
            if (group.newtonAllowed && !group.newtonOn && options.newtonSteps && !options.beforeTasks) {
                const bool slowStep = !accepted || before - group.residual < kSlowReduction * before;
                group.slow = slowStep && worthStep && w.levelHasError(k, options.tolerance) ? group.slow + 1 : 0;
                group.newtonOn = w.nonlinearLevel(k) ? group.slow >= kSlowIterations : group.slow >= kCreepIterations && w.aboveMet(k, options.tolerance);
            } else if (group.newtonOn && worthStep && !accepted) {
                // Newton's model failed here: back to Gauss–Newton, which may switch again later
                group.newtonOn = false;
                group.slow = 0;
                group.mu = 0.0;
                group.nu = 2.0;
            }
            if (accepted) {
                w.q = w.qTrial;
                // the joints this step left on a limit it pushed them to (clamped, or the one that
                // shortened Newton's step)
                for (int i = 0; i < w.n; ++i)
                    if (w.scaleBase[i] != 0.0 && ((w.stepScale[i] == 0.0 && w.onLimit(i, w.q[i])) || w.pushedBeyond(i, w.q[i], w.dq[i])))
                        w.held[i] = 1.0;
            } else if (worthStep)
                w.evaluate(model, w.q, lastGroup);
            group.ref = group.residual;
            bool aboveGained = false;
            for (int j = 0; j < k; ++j)
                aboveGained |= w.groups[j].start - w.groups[j].residual > kNoiseTrade * options.tolerance;
            group.least = aboveGained ? group.ref : std::min(group.least, group.ref);
            group.stationary = !accepted;
            // restart: Newton's steps that gained less than kNewtonRunReduction in kNewtonRun
            if (!group.newtonOn)
                group.newtonRun = 0;
            else if (group.newtonRun++ == 0)
                group.runStart = before;
            if (group.newtonRun >= kNewtonRun) {
                if (group.runStart - group.residual < kNewtonRunReduction * group.runStart)
                    group.resetNewton();
                else
                    group.newtonRun = 0;
            }
            // stall test: the distance left to this level's optimum, extrapolated geometrically
            const double left = predicted / (1.0 - std::clamp(std::abs(rate), 0.0, 0.99));
            if (accepted && left > 0.5 * options.tolerance)
                improving = true;
            group.lastPredicted = accepted && alpha >= 1.0 ? predicted : 0.0;
            group.lastStep = w.dq;
        }
        // a level's extrapolated distance to its optimum counts only if the iteration as a whole
        // lowered some level: a rest pose that wins back each iteration what the hand's step took
        // from it (a cycle that moves no joint by 1e-11) promises much and gains nothing
        if (improving) {
            improving = false;
            for (int k = 0; k <= lastGroup; ++k)
                improving |= w.groups[k].start - w.groups[k].residual > kNetReduction * w.groups[k].start;
        }
        if (w.outOfTime) {
            // a pass that would overrun the deadline was not started: the last accepted q stands
            w.evaluate(model, w.q, lastGroup);
            result.status = SolveStatus::BudgetExhausted;
            break;
        }
        // stall: no level has a meaningful distance left to its optimum. A level stalled at a
        // singular configuration (its J N has lost rank, as a stretched arm's does) may sit on a
        // saddle where its gradient vanishes: it is nudged once along the directions it cannot see
        // at first order, and the solve goes on when that lowers it. A level whose step was refused
        // for a gain at noise level (kNoiseTrade) is nudged at once, without waiting for the stall.
        // An iteration in which no level had a step worth trying, or one that moved nothing at all
        // after another that did not either, repeats itself: the configuration is a fixed point of
        // the iteration without waiting for the count
        const double motion = (w.q - w.qStart).lpNorm<Eigen::Infinity>();
        quiet = !stepped || (motion == 0.0 && still) ? kQuietIterations : motion < kQuietMotion ? quiet + 1 : 0;
        still = motion == 0.0;
        const bool stalled = !improving && quiet >= kQuietIterations;
        if ((stalled || noiseHeld >= 0) && !allConverged()) {
            // the nudge counts as an iteration: a solve with none left returns where it settled
            bool escaped = false;
            for (int k = 0; k <= lastGroup && !escaped && iterations < options.maxIterations; ++k) {
                Workspace::Group& group = w.groups[k];
                if (group.escaped || !w.levelHasError(k, options.tolerance) || group.residual <= kNoiseFloor || (!stalled && k != noiseHeld))
                    continue;
                w.jacobians(model, k);
                w.levelStep(k, w.q, w.dq);
                if (w.outOfTime)
                    break;
                if (!w.rankDeficient(k))
                    continue;
                group.escaped = true;
                escaped = w.escape(model, k, lastGroup);
            }
            if (w.outOfTime) {
                result.status = SolveStatus::BudgetExhausted;
                break;
            }
            if (escaped) {
                ++iterations;
                for (auto& group : w.groups) {
                    group.lastPredicted = 0.0;
                    group.least = std::numeric_limits<double>::infinity();
                }
                quiet = 0;
                still = false;
                continue;
            }
            if (stalled) {
                result.status = limitsActive ? SolveStatus::LimitedByJointLimits : SolveStatus::ClosestReachable;
                break;
            }
        }
    }

    // per-level analysis at the final configuration when no iteration ran
    for (int k = 0; k <= lastGroup && !w.outOfTime; ++k) {
        if (!w.groups[k].analysed) {
            w.jacobians(model, k);
            w.levelStep(k, w.q, w.dq);
        }
    }

    result.q = w.q;
    result.iterations = iterations;
    result.tasks.resize(w.items.size());
    if (!leftOut.empty()) {
        // the levels left out: their residuals at the final configuration, and the budget spent
        forwardKinematics(model, w.kin, w.q);
        if (options.beforeTasks)
            options.beforeTasks(w.kin);
        Eigen::VectorXd error;
        for (auto& item : w.items)
            if (item.group > lastGroup) {
                error.resize(item.dim);
                taskError(model, w.kin, *item.task, error);
                item.residual = error.norm();
            }
        result.status = SolveStatus::BudgetExhausted;
        result.note = leftOut;
    } else if (w.outOfTime) {
        result.note = w.overrun;
    }
    for (const auto& item : w.items)
        result.tasks[item.order] = TaskReport{item.task->id, item.key, item.residual};
    for (int k = 0; k <= lastGroup; ++k) {
        const auto& group = w.groups[k];
        result.levels.push_back(LevelReport{group.key, group.rows, group.rank, group.rows - group.trace});
    }
    result.timeMs = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    return result;
}

Result<Eigen::VectorXd> Solver::levelStep(const TaskStack& stack, const Eigen::VectorXd& q, int level, const SolverOptions& options)
{
    const Model& model = *m_model;
    Workspace& w = *m_workspace;
    int lastGroup = -1;
    if (auto error = prepare(stack, q, options, lastGroup, nullptr))
        return *error;
    w.timed = false;
    w.outOfTime = false;
    w.held.setZero();
    w.q = q;
    w.clampInto(w.q);
    for (int k = 0; k <= lastGroup; ++k) {
        if (w.groups[k].key != level)
            continue;
        w.evaluate(model, w.q, lastGroup);
        w.jacobians(model, k);
        w.levelStep(k, w.q, w.dq);
        return Eigen::VectorXd(w.dq);
    }
    return Error{"", "level " + std::to_string(level), "the stack has no enabled task at this level"};
}

} // namespace marionette

#pragma once
// Baking: a clip sampled at a fixed rate into a joint trajectory, every frame made by evaluateClip
// (evaluate.hpp): task-space segments re-solve the whole body at every sample, seeded by the
// joint-space interpolation at that time; joint-space segments take the interpolated joint values.
// Deterministic: the same project bakes to the same numbers, and each frame equals the editor's.
//
// Times are playback times (clip time / speed) in seconds; positions rad or m, velocities rad/s or
// m/s, accelerations rad/s² or m/s², one row per degree of freedom, one column per frame.

#include "marionette/evaluate.hpp"
#include "marionette/model.hpp"
#include "marionette/motion.hpp"
#include "marionette/project.hpp"
#include "marionette/result.hpp"
#include "marionette/solver.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace marionette {

// Wraps a Solver (which must outlive the function).
SolveFunction solverFunction(Solver& solver);

struct BakeOptions {
    double rate = 0.0; // Hz; 0 takes the project's export rate
    // called after each frame with (frames done, frames in all); may be empty
    std::function<void(int, int)> progress;
    // asked after each frame; when it answers true the bake stops with an error saying so
    std::function<bool()> cancelled;
    // The playback time range kept, s: the whole clip is baked (so derivatives at the range's ends
    // are those of the clip), then frames outside [startTime, endTime] are dropped and the kept
    // ones are timed from 0.
    double startTime = 0.0;
    double endTime = std::numeric_limits<double>::infinity();
    // By default a trajectory starts and ends at rest (zero velocity and acceleration at the first
    // and last frame) for a controller to accept it: the time parameterisation eases in and out
    // (restRampSeconds). True keeps the clip's own velocities at its ends, as does the project's
    // `export.keep_end_velocities`.
    bool keepEndVelocities = false;
};

// Playback seconds over which a clip's timing eases from rest to its own pace (and back): a tenth
// of the clip, at most this.
inline constexpr double restRampSeconds = 0.5;

struct BakedClip {
    std::string clipId;
    std::string clipName;
    double rate = 100.0;                 // Hz
    double speed = 1.0;                  // the clip's speed factor when baked
    bool loop = false;
    std::string urdfSha256;
    std::vector<std::string> jointNames; // one per degree of freedom, in the model's order
    std::vector<std::string> taskIds;    // the stack's tasks, in stack order
    int anchorLink = 0;
    Eigen::Isometry3d anchorInWorld = Eigen::Isometry3d::Identity();

    // s, playback time of the last frame: the clip's end, which may fall between two ticks of the
    // 1/rate grid; infinity leaves every frame on the grid
    double lastTime = std::numeric_limits<double>::infinity();
    bool restsAtStart = false; // the first frame has zero velocity and acceleration (the clip's own, or eased in)
    bool restsAtEnd = false;   // and the last one

    Eigen::MatrixXd positions;     // dofCount × frames
    Eigen::MatrixXd velocities;    // dofCount × frames
    Eigen::MatrixXd accelerations; // dofCount × frames
    Eigen::MatrixXd residuals;     // tasks × frames: norm of each active task's error, NaN when inactive
    std::vector<InterpolationSpace> spaces; // per frame: how the frame was made
    std::vector<double> clipTimes;          // per frame: the clip time it shows (s; the ends' easing makes it differ from time(f) × speed)
    int solves = 0;                // task-space samples solved
    int solverIterations = 0;      // summed over the solves

    int frameCount() const { return static_cast<int>(positions.cols()); }
    double time(int frame) const { return std::min(frame / rate, lastTime); } // s, playback time
    double duration() const { return frameCount() > 0 ? time(frameCount() - 1) : 0.0; }
    // the largest residual of any active task that is not a posture task, and which task
    double worstResidual(const Project& project, std::string* taskId = nullptr) const;
};

// Bakes `clip` of `project` for `model`. `solve` may be empty when every segment is in joint space.
// Fails on a clip without keyframes, a rate that is not positive and finite, a range that keeps no
// frame, a solver error, or when cancelled.
Result<BakedClip> bakeClip(const Project& project, const Model& model, const Clip& clip, const SolveFunction& solve,
                           const BakeOptions& options = {});

// Frames `first` to `last` (inclusive) of a baked clip, timed from 0.
BakedClip cropFrames(const BakedClip& baked, int first, int last);

// Number of frames a clip bakes to at `rate`: every 1/rate s of playback and the clip's end (the
// last frame, also when it falls between two ticks).
int frameCountOf(const Clip& clip, double rate);

// Whether the frame at clip time `time` is solved (its segment, or a segment ending at the key it
// sits on, is in task space) rather than interpolated in joint space.
bool solvedAt(const Clip& clip, double time);

// Whether a clip needs the solver (some segment is in task space).
bool needsSolver(const Clip& clip);

} // namespace marionette

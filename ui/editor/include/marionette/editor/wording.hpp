#pragma once
// The words the editor shows for what the solver and the feasibility check found. Every status,
// violation and task kind is worded here, once, as a sentence a person reads, with the units an
// animator uses (cm or mm, degrees); no panel prints the engine's identifiers.

#include <marionette/feasibility.hpp>
#include <marionette/solver.hpp>
#include <marionette/tasks.hpp>

#include <QString>

namespace marionette::editor {

// A task within this residual (m or rad) counts as met in the editor's displays.
constexpr double ReachedResidual = 1e-3;

// "position", "centre of mass", "rest pose", …
QString taskKindName(TaskKind kind);
// What a task moves, for a sentence: "r_hand", "the centre of mass", "the rest pose".
QString taskSubject(const Task& task, const Model& model);
// A task's residual with its unit: "6.6 cm", "12°", "0.05 (m and rad)" for poses.
QString residualText(const Task& task, const Model& model, double residual);
// A value in one of the feasibility check's units ("rad", "m/s", "rad/s^2", "m or rad"), in the
// editor's units: degrees for angles, cm or mm for lengths.
QString quantityText(double value, const std::string& unit);

// Whether a task of the last solve missed its target (a rest pose always gives way: never).
bool taskMissed(const Task& task, const TaskReport& report);

// The last solve in one sentence: "Every task is met." or, for the worst missed task,
// "r_hand cannot reach its target; it is as close as it gets, 6.6 cm short."
QString solveSummary(const SolveResult& result, const TaskStack& stack, const Model& model);

// Whether a level's rank defect means one of its tasks cannot be met: a level whose tasks all
// meet their targets, or that only holds a rest pose, has room to spare, whatever its defect.
bool defectMatters(const LevelReport& level, const SolveResult& result, const TaskStack& stack);

// One violation of the feasibility check as a sentence, times in s of playback:
// "r_elbow moves too fast from 0.40 to 0.80 s: up to 250°/s, its limit is 180°/s".
// `stack` and `model` name the task of a residual violation; either may be null.
QString violationText(const Violation& violation, const TaskStack* stack = nullptr, const Model* model = nullptr);

} // namespace marionette::editor

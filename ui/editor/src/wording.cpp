// The words for the solver's statuses, the feasibility check's violations and the task kinds.
#include "marionette/editor/wording.hpp"

#include <marionette/task_kind.hpp>

#include <QObject>

#include <cmath>

namespace marionette::editor {

namespace {

QString tr(const char* text) { return QObject::tr(text); }

QString number(double value, int digits = 2)
{
    return QString::number(value, 'g', std::max(1, digits + int(std::floor(std::log10(std::max(std::abs(value), 1e-12)))) + 1));
}

// metres as a person says them: mm below a centimetre, cm below a metre
QString length(double metres)
{
    const double a = std::abs(metres);
    if (a < 0.01)
        return tr("%1 mm").arg(metres * 1000.0, 0, 'f', a < 0.001 ? 2 : 1);
    if (a < 1.0)
        return tr("%1 cm").arg(metres * 100.0, 0, 'f', 1);
    return tr("%1 m").arg(metres, 0, 'f', 2);
}

QString angle(double radians)
{
    const double degrees = radians * 180.0 / M_PI;
    return tr("%1°").arg(degrees, 0, 'f', std::abs(degrees) < 10.0 ? 1 : 0);
}

QString seconds(double time) { return QString::number(time, 'f', 2); }

QString fromStd(const std::string& text) { return QString::fromStdString(text); }

bool isPrismatic(const Model& model, int dof)
{
    return dof >= 0 && dof < model.dofCount() && model.joints[model.dofJoints[dof]].type == JointType::Prismatic;
}

} // namespace

QString taskKindName(TaskKind kind)
{
    const std::string_view name = behaviourOf(kind).humanName;
    return QString::fromUtf8(name.data(), qsizetype(name.size()));
}

QString taskSubject(const Task& task, const Model& model)
{
    const TaskSubject subject = behaviourOf(task.kind).subject;
    switch (subject) {
    case TaskSubject::CenterOfMass: return tr("the centre of mass");
    case TaskSubject::AllJoints: return tr("the rest pose");
    case TaskSubject::Joint:
        return task.dof >= 0 && task.dof < model.dofCount() ? fromStd(model.joints[model.dofJoints[task.dof]].name) : fromStd(task.id);
    case TaskSubject::LinkPair: return tr("the loop %1").arg(fromStd(task.name.empty() ? task.id : task.name));
    case TaskSubject::Link: break;
    }
    return task.link >= 0 && task.link < model.linkCount() ? fromStd(model.links[task.link].name) : fromStd(task.id);
}

QString residualText(const Task& task, const Model& model, double residual)
{
    const ErrorUnit unit = behaviourOf(task.kind).errorUnit;
    switch (unit) {
    case ErrorUnit::Length: return length(residual);
    case ErrorUnit::Angle: return angle(residual);
    case ErrorUnit::JointUnit: return isPrismatic(model, task.dof) ? length(residual) : angle(residual);
    case ErrorUnit::Mixed: return tr("%1 (m and rad)").arg(number(residual));
    }
    return number(residual);
}

QString quantityText(double value, const std::string& unit)
{
    if (unit == "rad")
        return angle(value);
    if (unit == "rad/s")
        return tr("%1/s").arg(angle(value));
    if (unit == "rad/s^2")
        return tr("%1/s²").arg(angle(value));
    if (unit == "m")
        return length(value);
    if (unit == "m/s")
        return tr("%1/s").arg(length(value));
    if (unit == "m/s^2")
        return tr("%1/s²").arg(length(value));
    return tr("%1 (m and rad)").arg(number(value));
}

bool taskMissed(const Task& task, const TaskReport& report)
{
    return task.enabled && task.kind != TaskKind::Posture && report.residual > ReachedResidual;
}

QString solveSummary(const SolveResult& result, const TaskStack& stack, const Model& model)
{
    // the missed task that is most important, then furthest off
    const Task* worst = nullptr;
    double worstResidual = 0.0;
    int worstLevel = 0;
    for (const TaskReport& report : result.tasks) {
        const Task* task = stack.find(report.id);
        if (!task || !taskMissed(*task, report))
            continue;
        if (!worst || report.level < worstLevel || (report.level == worstLevel && report.residual > worstResidual)) {
            worst = task;
            worstResidual = report.residual;
            worstLevel = report.level;
        }
    }
    if (!worst) {
        if (result.status == SolveStatus::BudgetExhausted)
            return tr("Every task is within 1 mm; the solver stopped at its time budget while still refining.");
        return tr("Every task is met.");
    }
    const QString subject = taskSubject(*worst, model);
    const QString shortBy = residualText(*worst, model, worstResidual);
    switch (result.status) {
    case SolveStatus::Converged:
    case SolveStatus::ClosestReachable:
        return tr("%1 cannot reach its target; it is as close as it gets, %2 short.").arg(subject, shortBy);
    case SolveStatus::LimitedByJointLimits:
        return tr("%1 is held back by a joint at its limit, %2 short of its target.").arg(subject, shortBy);
    case SolveStatus::BudgetExhausted:
        return tr("The solver ran out of time while still getting closer: %1 is %2 short of its target. Let go or keep still to finish.")
            .arg(subject, shortBy);
    }
    return {};
}

bool defectMatters(const LevelReport& level, const SolveResult& result, const TaskStack& stack)
{
    if (level.rankDefect <= 0.5)
        return false;
    for (const TaskReport& report : result.tasks) {
        const Task* task = stack.find(report.id);
        if (task && report.level == level.level && task->kind != TaskKind::LoopClosure && taskMissed(*task, report))
            return true;
    }
    return false;
}

QString violationText(const Violation& v, const TaskStack* stack, const Model* model)
{
    const QString subject = fromStd(v.subject);
    const QString when = v.endTime - v.startTime < 1e-9 ? tr("at %1 s").arg(seconds(v.startTime))
                                                        : tr("from %1 to %2 s").arg(seconds(v.startTime), seconds(v.endTime));
    const QString worst = quantityText(v.worstValue, v.unit);
    const QString limit = quantityText(v.limit, v.unit);
    switch (v.kind) {
    case ViolationKind::PositionLimit:
        return tr("%1 goes past its joint limit %2: it reaches %3, the limit is %4").arg(subject, when, worst, limit);
    case ViolationKind::VelocityLimit:
        return tr("%1 moves too fast %2: up to %3, its limit is %4").arg(subject, when, worst, limit);
    case ViolationKind::AccelerationLimit:
        return tr("%1 speeds up or slows down too sharply %2: up to %3, the limit is %4").arg(subject, when, worst, limit);
    case ViolationKind::Balance:
        if (v.worstValue < 0.0)
            return tr("The centre of mass leaves the feet's support %1: %2 outside it").arg(when, length(-v.worstValue));
        return tr("The centre of mass comes close to the edge of the support %1: %2 inside, the margin is %3").arg(when, worst, limit);
    case ViolationKind::LoopClosure:
        return tr("The loop %1 opens %2, by up to %3").arg(subject, when, worst);
    case ViolationKind::TaskResidual: {
        const Task* task = stack ? stack->find(v.subject) : nullptr;
        if (task && model)
            return tr("%1 misses its target %2, by up to %3").arg(taskSubject(*task, *model), when, residualText(*task, *model, v.worstValue));
        return tr("The task %1 misses its target %2, by up to %3").arg(subject, when, worst);
    }
    case ViolationKind::SelfCollision:
        if (v.worstValue < 0.0)
            return tr("%1 collide %2, up to %3 deep").arg(subject.split(QStringLiteral(" / ")).join(tr(" and ")), when, length(-v.worstValue));
        return tr("%1 touch %2").arg(subject.split(QStringLiteral(" / ")).join(tr(" and ")), when);
    }
    return {};
}

} // namespace marionette::editor

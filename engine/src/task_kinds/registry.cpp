// The registry of task kinds: the one place that maps a TaskKind to its behaviour. A new kind
// is its enumerator in tasks.hpp, its file beside this one and its line in `registered`; the
// compiler (-Wswitch) reports an enumerator without a line.

#include "support.hpp"

#include <cassert>

namespace marionette {

namespace {

const TaskKindBehaviour* registered(TaskKind kind)
{
    switch (kind) {
    case TaskKind::Position: return &kinds::positionKind();
    case TaskKind::Orientation: return &kinds::orientationKind();
    case TaskKind::AxisAlignment: return &kinds::axisAlignmentKind();
    case TaskKind::Pose: return &kinds::poseKind();
    case TaskKind::CenterOfMass: return &kinds::centerOfMassKind();
    case TaskKind::JointValue: return &kinds::jointValueKind();
    case TaskKind::Posture: return &kinds::postureKind();
    case TaskKind::LoopClosure: return &kinds::loopClosureKind();
    }
    return nullptr; // past the last enumerator
}

} // namespace

const TaskKindBehaviour& behaviourOf(TaskKind kind)
{
    const TaskKindBehaviour* behaviour = registered(kind);
    assert(behaviour && behaviour->kind == kind);
    return *behaviour;
}

const std::vector<const TaskKindBehaviour*>& taskKinds()
{
    // the enumerators count up from 0 without gaps: the first value without a behaviour ends them
    static const std::vector<const TaskKindBehaviour*> all = [] {
        std::vector<const TaskKindBehaviour*> list;
        for (int i = 0; const TaskKindBehaviour* behaviour = registered(static_cast<TaskKind>(i)); ++i)
            list.push_back(behaviour);
        return list;
    }();
    return all;
}

std::optional<TaskKind> taskKindNamed(std::string_view name)
{
    for (const TaskKindBehaviour* behaviour : taskKinds())
        if (behaviour->name == name)
            return behaviour->kind;
    return std::nullopt;
}

} // namespace marionette

#pragma once
// What the document's source files share and nothing else sees.

#include "marionette/editor/document.hpp"

#include <marionette/tasks.hpp>

#include <QString>

#include <optional>
#include <string>
#include <vector>

namespace marionette::editor {

// Undo command kinds; edits of one kind with one non-zero drag id merge into a single entry.
enum CommandKind { JointValueKind = 2, MoveKeysKind = 3 };

// The editor's frame budget for a solve while scrubbing, playing or dragging, ms.
inline constexpr double frameBudgetMs = 30.0;

// A task the drag of a link without one adds for the length of the drag.
inline bool isTemporary(const Task& task) { return task.id.rfind("drag_", 0) == 0; }

// One side, before or after, of a hot edit of the pose (a drag, a target moved or turned, a joint
// set, a pose pasted): the evaluation, and only the authored parts the edit touched.
struct Document::PoseSide {
    Eigen::VectorXd q; // evaluated (rad or m per degree of freedom)
    TaskStack shown;   // evaluated
    bool unkeyed = false;
    std::optional<SolveResult> lastSolve;
    std::vector<Task> authored;              // the authored tasks the edit changed, as on this side
    std::string clip;                        // the clip whose key the edit changed; empty: none
    std::string keyId;                       // that key
    std::optional<Keyframe> key;             // as on this side; nullopt: the key is not there
    std::optional<std::vector<bool>> locked; // the solver's locks, when the edit changed them
};

// A drag session (Document::beginDrag … commitDrag or cancelDrag).
struct Document::Drag {
    PoseSide before;          // the evaluation when the drag started; the drag touches nothing else
    std::string task;         // the task moved
    bool temporary = false;   // added for the drag; gone when it ends
    bool moved = false;       // an update happened (a click moves nothing)
    bool becamePose = false;  // a ring turned a position task: it now holds an orientation too
    // tasks on links the temporary task's link carries (a hand beyond a dragged forearm), at its
    // level or below: left out of the drag's solves, then set to where the drag put their links
    std::vector<std::string> carried;
    QString name;             // for the undo text
};

} // namespace marionette::editor

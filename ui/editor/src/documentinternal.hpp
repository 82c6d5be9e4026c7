#pragma once
// What the document's source files share and nothing else sees.

#include "marionette/editor/document.hpp"

#include <marionette/tasks.hpp>

#include <QString>

#include <string>

namespace marionette::editor {

// Undo command kinds; edits of one kind with one non-zero drag id merge into a single entry.
enum CommandKind { JointValueKind = 2, MoveKeysKind = 3 };

// The editor's frame budget for a solve while scrubbing, playing or dragging, ms.
inline constexpr double frameBudgetMs = 30.0;

// A task the drag of a link without one adds for the length of the drag.
inline bool isTemporary(const Task& task) { return task.id.rfind("drag_", 0) == 0; }

// A drag session (Document::beginDrag … commitDrag or cancelDrag).
struct Document::Drag {
    DocumentState before;     // the one snapshot of the drag, taken at its start
    std::string task;         // the task moved
    bool temporary = false;   // added for the drag; gone when it ends
    bool moved = false;       // an update happened (a click moves nothing)
    bool becamePose = false;  // a ring turned a position task: it now holds an orientation too
    QString name;             // for the undo text
};

} // namespace marionette::editor

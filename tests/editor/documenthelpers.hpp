#pragma once
// Helpers on the editor's document shared by its tests.

#include <marionette/editor/document.hpp>

#include <string>
#include <vector>

namespace marionette::test {

// Removes every task on `link` (the automatic robot setup puts its own on hands and tools), so a
// case can set up the tasks it is about on that link alone.
inline void removeTasksOnLink(editor::Document& document, int link)
{
    std::vector<std::string> ids;
    for (const Task& task : document.stack().tasks)
        if (task.link == link)
            ids.push_back(task.id);
    for (const std::string& id : ids)
        document.removeTask(id);
}

} // namespace marionette::test

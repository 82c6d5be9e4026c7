#pragma once
// The sample projects: where they are, and that they are templates. A project opened from the
// installed samples (share/marionette/projects beside the programs) or from the source tree's
// resources opens as an untitled copy, so that saving asks where and no autosave or export ever
// writes into the install or the source tree.

#include <QString>
#include <QStringList>

namespace marionette::editor {

// The folders that hold the read-only sample projects (those that exist).
QStringList sampleFolders();

// Whether `path` lies in one of them (or in the install's or the source tree's data at all).
bool isInSampleFolder(const QString& path);

// A folder to propose for writing (save, export) next to `projectPath`: its folder, unless that is
// empty or a sample folder, then the user's documents folder.
QString writableFolderFor(const QString& projectPath);

} // namespace marionette::editor

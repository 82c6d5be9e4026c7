#pragma once
// File → Import Motion… and File → Retarget to Robot…: ask for the files, run the engine's import
// (joint trajectories, BVH) or retargeting in the background behind a progress dialog that can
// cancel, save the new project and return its path (empty when cancelled or failed, after saying
// why). The main window then opens the project like any other.

#include <QString>
#include <QStringList>

class QWidget;

namespace marionette::editor {

class Document;

// `current` (may be null) offers its robot as the default target.
QString importMotionInteractively(QWidget* parent, const Document* current, const QStringList& packagePaths);
QString retargetInteractively(QWidget* parent, const Document& current, const QStringList& packagePaths);

} // namespace marionette::editor

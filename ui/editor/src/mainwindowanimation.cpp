// The main window's animation side: the Animation menu, onion skin and paths, export.
#include "marionette/editor/mainwindow.hpp"

#include "marionette/editor/analysis.hpp"
#include "marionette/editor/document.hpp"
#include "marionette/editor/exportdialog.hpp"
#include "marionette/editor/onionskin.hpp"
#include "marionette/editor/timeline.hpp"
#include "marionette/editor/viewport.hpp"

#include <QAction>
#include <QActionGroup>
#include <QCheckBox>
#include <QInputDialog>
#include <QMenu>
#include <QMenuBar>

namespace marionette::editor {

// ---- animation ------------------------------------------------------------------------------

void MainWindow::createAnimationMenu()
{
    QMenu* menu = menuBar()->addMenu(tr("&Animation"));
    // playing draws as a drag does: fluid first, full quality when it stops
    connect(m_timelinePanel->playback(), &Playback::stateChanged, this, [this] { m_viewport->setInteractive(m_timelinePanel->playback()->isPlaying()); });
    const auto action = [this, menu](const QString& text, const QKeySequence& shortcut, auto&& slot) {
        QAction* a = menu->addAction(text);
        a->setShortcut(shortcut);
        connect(a, &QAction::triggered, this, slot);
        return a;
    };
    Playback* playback = m_timelinePanel->playback();
    action(tr("&Play / Pause"), QKeySequence(Qt::Key_Space), [playback] { playback->togglePlay(); });
    action(tr("&Stop"), QKeySequence(Qt::SHIFT | Qt::Key_Space), [playback] { playback->stop(); });
    action(tr("Previous &Frame"), QKeySequence(Qt::Key_Comma), [playback] { playback->stepFrame(-1); });
    action(tr("&Next Frame"), QKeySequence(Qt::Key_Period), [playback] { playback->stepFrame(1); });
    action(tr("Previous &Key"), QKeySequence(Qt::Key_BracketLeft), [playback] { playback->stepKey(-1); });
    action(tr("Next K&ey"), QKeySequence(Qt::Key_BracketRight), [playback] { playback->stepKey(1); });
    menu->addSeparator();
    action(tr("&Key the Pose"), QKeySequence(Qt::Key_K), [this] {
        if (m_document && m_document->currentClip())
            m_document->addKey(m_timelinePanel->view()->snap(m_document->currentTime()));
    });
    action(tr("&Discard Unkeyed Change"), QKeySequence(Qt::ALT | Qt::Key_K), [this] {
        if (m_document)
            m_document->discardUnkeyedChange();
    });
    QAction* autoKey = menu->addAction(tr("&Auto-key"));
    autoKey->setCheckable(true);
    autoKey->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_K));
    connect(autoKey, &QAction::toggled, this, [this](bool on) {
        if (auto* box = m_timelinePanel->findChild<QCheckBox*>(QStringLiteral("autoKey")))
            box->setChecked(on);
    });
    if (auto* box = m_timelinePanel->findChild<QCheckBox*>(QStringLiteral("autoKey")))
        connect(box, &QCheckBox::toggled, autoKey, &QAction::setChecked);
    action(tr("Delete Selected Keys"), QKeySequence(), [this] { m_timelinePanel->view()->deleteKeys(); });
    menu->addSeparator();
    action(tr("Play Range &Start Here"), QKeySequence(Qt::Key_I), [this, playback] {
        if (m_document && m_document->currentClip())
            playback->setRange(std::pair{m_document->currentTime(), playback->range() ? playback->range()->second : m_document->currentClip()->duration});
    });
    action(tr("Play Range &End Here"), QKeySequence(Qt::Key_O), [this, playback] {
        if (m_document && m_document->currentClip())
            playback->setRange(std::pair{playback->range() ? playback->range()->first : 0.0, m_document->currentTime()});
    });
    action(tr("&Clear Play Range"), QKeySequence(Qt::ALT | Qt::Key_O), [playback] { playback->setRange(std::nullopt); });
    menu->addSeparator();
    QMenu* onion = menu->addMenu(tr("&Onion Skin"));
    auto* group = new QActionGroup(this);
    std::vector<std::pair<QAction*, OnionSkin>> modes;
    for (const auto& [text, mode, key] : {std::tuple{tr("&Off"), OnionSkin::Off, QKeySequence()},
                                          std::tuple{tr("Neighbouring &Keys"), OnionSkin::Keys, QKeySequence(Qt::Key_G)},
                                          std::tuple{tr("±N &Frames"), OnionSkin::Frames, QKeySequence()}}) {
        QAction* a = onion->addAction(text);
        a->setCheckable(true);
        a->setChecked(mode == m_onionSkin);
        a->setShortcut(key);
        a->setActionGroup(group);
        modes.emplace_back(a, mode);
    }
    for (const auto& [a, mode] : modes) {
        const OnionSkin chosen = mode;
        connect(a, &QAction::triggered, this, [this, chosen, modes] {
            // G switches the key ghosts on and off
            setOnionSkin(chosen == OnionSkin::Keys && m_onionSkin == OnionSkin::Keys ? OnionSkin::Off : chosen, m_onionFrames);
            for (const auto& [other, otherMode] : modes)
                other->setChecked(otherMode == m_onionSkin);
        });
    }
    onion->addSeparator();
    onion->addAction(tr("Frames…"), this, [this] {
        bool ok = false;
        const int frames = QInputDialog::getInt(this, tr("Onion skin"), tr("Ghosts this many frames before and after the current time:"), m_onionFrames, 1,
                                                30, 1, &ok);
        if (ok)
            setOnionSkin(OnionSkin::Frames, frames);
    });
    QAction* paths = menu->addAction(tr("Effector &Paths"));
    paths->setCheckable(true);
    paths->setShortcut(QKeySequence(Qt::SHIFT | Qt::Key_G));
    connect(paths, &QAction::toggled, this, &MainWindow::setShowPaths);
    menu->addSeparator();
    action(tr("Fix &Timing"), QKeySequence(), [this] { m_timelinePanel->fixTiming(); });
    action(tr("E&xport Trajectory…"), QKeySequence(Qt::CTRL | Qt::Key_E), [this] { exportTrajectory(); });
}

void MainWindow::setOnionSkin(OnionSkin mode, int frames)
{
    m_onionSkin = mode;
    m_onionFrames = std::clamp(frames, 1, 30);
    updateOnionSkin();
}

void MainWindow::setShowPaths(bool on)
{
    m_showPaths = on;
    updateOnionSkin();
}

void MainWindow::updateOnionSkin()
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip || clip->keyframes.empty() || (m_onionSkin == OnionSkin::Off && !m_showPaths)) {
        // nothing to draw: no work on every frame of playback
        if (!m_viewport->ghosts().empty())
            m_viewport->setGhosts({});
        if (!m_viewport->paths().empty())
            m_viewport->setPaths({});
        return;
    }
    // the background bake's frames when they are the current clip's
    const auto latest = m_analysis->latest();
    const bool current = latest && latest->clipId == clip->id && latest->error.empty() && latest->baked.frameCount() > 0;
    const BakedClip* baked = current ? &latest->baked : nullptr;
    const OnionSkinMode mode = m_onionSkin == OnionSkin::Keys ? OnionSkinMode::Keys : m_onionSkin == OnionSkin::Frames ? OnionSkinMode::Frames : OnionSkinMode::Off;
    m_viewport->setGhosts(onionSkinGhosts(*m_document, *clip, baked, mode, m_onionFrames));
    std::vector<Path> paths;
    if (m_showPaths && m_document->selectedLink() >= 0)
        paths.push_back(effectorPath(*m_document, *clip, baked, m_document->selectedLink()));
    m_viewport->setPaths(std::move(paths));
}

void MainWindow::exportTrajectory()
{
    if (!m_document || m_document->clips().empty()) {
        showError(tr("Nothing to export"), tr("The project has no clip: add one on the timeline first."));
        return;
    }
    ExportDialog dialog(*m_document, this);
    dialog.exec();
}

} // namespace marionette::editor

#include "marionette/editor/curves.hpp"

#include "marionette/editor/analysis.hpp"
#include "marionette/editor/document.hpp"

#include <QCheckBox>
#include <QHBoxLayout>
#include <QListWidget>
#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <QVBoxLayout>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace marionette::editor {

namespace {
constexpr double Left = 56.0, Right = 12.0, Top = 10.0, Bottom = 20.0; // px of the plot's margins

QColor curveColor(int index)
{
    static const QColor colors[] = {QColor(90, 170, 255), QColor(255, 150, 60), QColor(120, 220, 120), QColor(230, 100, 220),
                                    QColor(240, 220, 80), QColor(80, 220, 220), QColor(255, 110, 110), QColor(180, 180, 255)};
    return colors[index % 8];
}
} // namespace

CurveView::CurveView(QWidget* parent) : QWidget(parent)
{
    setObjectName(QStringLiteral("curveView"));
    setMinimumHeight(120);
}

void CurveView::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    m_joints.clear();
    m_highlight = -1;
    if (m_document) {
        connect(m_document, &Document::clipsChanged, this, qOverload<>(&QWidget::update));
        connect(m_document, &Document::timeChanged, this, qOverload<>(&QWidget::update));
        connect(m_document, &Document::limitsChanged, this, qOverload<>(&QWidget::update));
    }
    update();
}

void CurveView::setAnalysis(ClipAnalysis* analysis)
{
    m_analysis = analysis;
    connect(analysis, &ClipAnalysis::finished, this, qOverload<>(&QWidget::update));
}

void CurveView::setJoints(std::vector<int> dofs)
{
    m_joints = std::move(dofs);
    if (std::find(m_joints.begin(), m_joints.end(), m_highlight) == m_joints.end())
        m_highlight = m_joints.empty() ? -1 : m_joints.front();
    update();
}

void CurveView::setShowVelocity(bool on)
{
    m_velocity = on;
    update();
}

double CurveView::factor(int dof) const
{
    const Model& model = m_document->model();
    return model.joints[model.dofJoints[dof]].type == JointType::Prismatic ? 1000.0 : 180.0 / std::numbers::pi;
}

std::optional<double> CurveView::valueAt(int dof, double time, bool velocity) const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip || clip->keyframes.empty() || dof < 0 || dof >= m_document->model().dofCount())
        return std::nullopt;
    time = std::clamp(time, 0.0, clip->duration);
    if (solvedAt(*clip, time)) {
        const auto latest = m_analysis ? m_analysis->latest() : nullptr;
        if (!latest || latest->clipId != clip->id || !latest->error.empty() || latest->baked.frameCount() == 0)
            return std::nullopt;
        const BakedClip& baked = latest->baked;
        const int frame = std::clamp(int(std::lround(time / baked.speed * baked.rate)), 0, baked.frameCount() - 1);
        return velocity ? baked.velocities(dof, frame) : baked.positions(dof, frame);
    }
    Eigen::VectorXd q, qd;
    sampleJointSpace(*clip, time, q, &qd);
    if (q.size() != m_document->model().dofCount())
        return std::nullopt;
    return velocity ? qd[dof] * clip->speed : q[dof];
}

CurveView::Range CurveView::displayRange() const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    Range range{std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};
    if (!clip)
        return {-1, 1};
    const int samples = 200;
    for (const int dof : m_joints) {
        for (int i = 0; i <= samples; ++i) {
            if (const auto v = valueAt(dof, clip->duration * i / samples, m_velocity)) {
                range.low = std::min(range.low, *v * factor(dof));
                range.high = std::max(range.high, *v * factor(dof));
            }
        }
    }
    if (!std::isfinite(range.low))
        return {-1, 1};
    // the soft limits join the range when they are near enough to matter
    const double span = std::max(1e-3, range.high - range.low);
    for (const int dof : m_joints) {
        const double lower = (m_velocity ? -m_document->model().joints[m_document->model().dofJoints[dof]].limits.velocity : m_document->lowerLimits()[dof]) * factor(dof);
        const double upper = (m_velocity ? m_document->model().joints[m_document->model().dofJoints[dof]].limits.velocity : m_document->upperLimits()[dof]) * factor(dof);
        if (std::isfinite(lower) && range.low - lower < span)
            range.low = std::min(range.low, lower);
        if (std::isfinite(upper) && upper - range.high < span)
            range.high = std::max(range.high, upper);
    }
    const double pad = std::max(1e-3, (range.high - range.low) * 0.08);
    return {range.low - pad, range.high + pad};
}

double CurveView::xOfTime(double time) const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    const double duration = clip ? clip->duration : 1.0;
    return Left + time / duration * (width() - Left - Right);
}

double CurveView::yOfValue(int dof, double value) const
{
    const Range range = displayRange();
    const double shown = value * factor(dof);
    return Top + (range.high - shown) / (range.high - range.low) * (height() - Top - Bottom);
}

int CurveView::jointAt(const QPointF& position) const
{
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip)
        return -1;
    const double time = std::clamp((position.x() - Left) / std::max(1.0, width() - Left - Right) * clip->duration, 0.0, clip->duration);
    int best = -1;
    double closest = 6.0;
    for (const int dof : m_joints) {
        const auto v = valueAt(dof, time, m_velocity);
        if (!v)
            continue;
        const double distance = std::abs(yOfValue(dof, *v) - position.y());
        if (distance <= closest) {
            closest = distance;
            best = dof;
        }
    }
    return best;
}

void CurveView::mousePressEvent(QMouseEvent* event)
{
    const int dof = jointAt(event->position());
    if (dof >= 0) {
        m_highlight = dof;
        update();
        emit jointClicked(dof);
    } else if (m_document && m_document->currentClip() && event->position().x() >= Left) {
        // a click off the curves moves the time
        const Clip* clip = m_document->currentClip();
        m_document->setCurrentTime((event->position().x() - Left) / std::max(1.0, width() - Left - Right) * clip->duration);
    }
}

void CurveView::paintEvent(QPaintEvent*)
{
    QPainter painter(this);
    painter.setRenderHint(QPainter::Antialiasing);
    painter.fillRect(rect(), palette().color(QPalette::Base));
    const Clip* clip = m_document ? m_document->currentClip() : nullptr;
    if (!clip || m_joints.empty()) {
        painter.setPen(palette().color(QPalette::PlaceholderText));
        painter.drawText(rect(), Qt::AlignCenter, clip ? tr("Choose joints on the left to see their curves") : tr("No clip"));
        return;
    }
    const Model& model = m_document->model();
    const Range range = displayRange();
    const QRectF plot(Left, Top, width() - Left - Right, height() - Top - Bottom);
    const auto y = [&](double shown) { return Top + (range.high - shown) / (range.high - range.low) * plot.height(); };

    // grid and value labels
    painter.setPen(palette().color(QPalette::Text));
    const bool prismaticOnly = std::all_of(m_joints.begin(), m_joints.end(), [&](int d) { return model.joints[model.dofJoints[d]].type == JointType::Prismatic; });
    const QString unit = m_velocity ? (prismaticOnly ? tr("mm/s") : tr("°/s")) : (prismaticOnly ? tr("mm") : tr("°"));
    for (int i = 0; i <= 4; ++i) {
        const double shown = range.low + (range.high - range.low) * i / 4.0;
        painter.setPen(QColor(128, 128, 128, 60));
        painter.drawLine(QPointF(Left, y(shown)), QPointF(plot.right(), y(shown)));
        painter.setPen(palette().color(QPalette::Text));
        painter.drawText(QRectF(0, y(shown) - 8, Left - 4, 16), Qt::AlignRight | Qt::AlignVCenter, QStringLiteral("%1 %2").arg(shown, 0, 'f', 1).arg(unit));
    }
    for (const Keyframe& key : clip->keyframes) {
        painter.setPen(QPen(QColor(128, 128, 128, 110), 1, Qt::DotLine));
        painter.drawLine(QPointF(xOfTime(key.time), Top), QPointF(xOfTime(key.time), plot.bottom()));
    }

    // limit bands of the highlighted joint: outside the URDF's range dark, outside the soft range lighter
    painter.save();
    painter.setClipRect(plot);
    if (m_highlight >= 0) {
        const int dof = m_highlight;
        const JointLimits& urdf = model.joints[model.dofJoints[dof]].limits;
        const double f = factor(dof);
        const double hardLow = m_velocity ? -urdf.velocity : urdf.lower, hardHigh = m_velocity ? urdf.velocity : urdf.upper;
        const double softLow = m_velocity ? hardLow : m_document->lowerLimits()[dof], softHigh = m_velocity ? hardHigh : m_document->upperLimits()[dof];
        const auto band = [&](double from, double to, const QColor& color) {
            if (std::isfinite(from) && std::isfinite(to) && to > from)
                painter.fillRect(QRectF(plot.left(), y(to * f), plot.width(), y(from * f) - y(to * f)), color);
        };
        if (std::isfinite(hardHigh) && hardHigh > 0) {
            band(softHigh, hardHigh, QColor(230, 170, 60, 50));
            band(hardHigh, std::max(hardHigh, range.high / f) + 1e6, QColor(220, 60, 60, 60));
            band(std::min(hardLow, range.low / f) - 1e6, hardLow, QColor(220, 60, 60, 60));
            band(hardLow, softLow, QColor(230, 170, 60, 50));
        }
    }

    // curves: red where they leave the soft limits (or the velocity limit)
    const int samples = std::max(50, int(plot.width()));
    std::vector<int> order = m_joints;
    std::stable_partition(order.begin(), order.end(), [&](int d) { return d != m_highlight; }); // the highlighted one on top
    const bool stale = !(m_analysis && m_analysis->isCurrent());
    for (const int dof : order) {
        const QColor color = curveColor(int(std::find(m_joints.begin(), m_joints.end(), dof) - m_joints.begin()));
        const JointLimits& urdf = model.joints[model.dofJoints[dof]].limits;
        const double low = m_velocity ? -urdf.velocity : m_document->lowerLimits()[dof];
        const double high = m_velocity ? urdf.velocity : m_document->upperLimits()[dof];
        std::optional<QPointF> previous;
        for (int i = 0; i <= samples; ++i) {
            const double time = clip->duration * i / samples;
            const auto v = valueAt(dof, time, m_velocity);
            if (!v) {
                previous.reset();
                continue;
            }
            const QPointF point(xOfTime(time), y(*v * factor(dof)));
            if (previous) {
                const bool violating = *v < low - 1e-9 || *v > high + 1e-9;
                const bool solved = solvedAt(*clip, time);
                QPen pen(violating ? QColor(240, 40, 40) : color, dof == m_highlight ? 2.4 : 1.4);
                if (solved && stale)
                    pen.setStyle(Qt::DashLine);
                painter.setPen(pen);
                painter.drawLine(*previous, point);
            }
            previous = point;
        }
    }
    painter.restore();

    // legend and cursor
    int x = int(Left) + 6;
    for (std::size_t i = 0; i < m_joints.size(); ++i) {
        const QString name = QString::fromStdString(model.joints[model.dofJoints[m_joints[i]]].name);
        painter.setPen(curveColor(int(i)));
        painter.drawText(QPointF(x, Top + 12), name);
        x += painter.fontMetrics().horizontalAdvance(name) + 14;
    }
    const double cursor = xOfTime(m_document->currentTime());
    painter.setPen(QPen(QColor(255, 80, 60), 1.5));
    painter.drawLine(QPointF(cursor, Top), QPointF(cursor, plot.bottom()));
    painter.setPen(palette().color(QPalette::Text));
    painter.drawText(QRectF(Left, plot.bottom() + 2, plot.width(), Bottom - 2), Qt::AlignRight,
                     tr("clip time, s (%1 s)").arg(clip->duration, 0, 'g', 4));
}

// ---- the panel ------------------------------------------------------------------------------

CurvePanel::CurvePanel(QWidget* parent) : QWidget(parent), m_view(new CurveView(this)), m_list(new QListWidget(this))
{
    setObjectName(QStringLiteral("curvePanel"));
    auto* layout = new QHBoxLayout(this);
    layout->setContentsMargins(4, 2, 4, 2);
    auto* side = new QVBoxLayout;
    m_list->setObjectName(QStringLiteral("curveJoints"));
    m_list->setMaximumWidth(200);
    m_list->setToolTip(tr("Joints whose curves are drawn"));
    side->addWidget(m_list, 1);
    m_velocity = new QCheckBox(tr("Velocity"), this);
    m_velocity->setToolTip(tr("Draw the joints' velocities (per second of playback) against their URDF velocity limits"));
    side->addWidget(m_velocity);
    layout->addLayout(side);
    layout->addWidget(m_view, 1);
    connect(m_velocity, &QCheckBox::toggled, m_view, &CurveView::setShowVelocity);
    connect(m_list, &QListWidget::itemChanged, this, [this] {
        if (m_updating)
            return;
        std::vector<int> dofs;
        for (int row = 0; row < m_list->count(); ++row)
            if (m_list->item(row)->checkState() == Qt::Checked)
                dofs.push_back(row);
        m_view->setJoints(dofs);
    });
    connect(m_view, &CurveView::jointClicked, this, [this](int dof) {
        if (!m_document)
            return;
        const Model& model = m_document->model();
        m_document->selectLink(model.joints[model.dofJoints[dof]].childLink);
        m_list->setCurrentRow(dof);
    });
}

void CurvePanel::setDocument(Document* document)
{
    if (m_document)
        disconnect(m_document, nullptr, this, nullptr);
    m_document = document;
    m_view->setDocument(document);
    rebuild();
    if (m_document)
        connect(m_document, &Document::selectionChanged, this, &CurvePanel::followSelection);
}

void CurvePanel::setAnalysis(ClipAnalysis* analysis)
{
    m_view->setAnalysis(analysis);
}

void CurvePanel::rebuild()
{
    m_updating = true;
    m_list->clear();
    if (m_document) {
        const Model& model = m_document->model();
        for (int dof = 0; dof < model.dofCount(); ++dof) {
            auto* item = new QListWidgetItem(QString::fromStdString(model.joints[model.dofJoints[dof]].name), m_list);
            item->setFlags(item->flags() | Qt::ItemIsUserCheckable);
            item->setCheckState(Qt::Unchecked);
        }
    }
    // a first look: the three joints the current clip moves most
    std::vector<int> busiest;
    if (const Clip* clip = m_document ? m_document->currentClip() : nullptr; clip && clip->keyframes.size() > 1) {
        const int n = m_document->model().dofCount();
        Eigen::VectorXd low = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity()), high = -low;
        for (const Keyframe& key : clip->keyframes) {
            if (key.q.size() != n)
                continue;
            low = low.cwiseMin(key.q);
            high = high.cwiseMax(key.q);
        }
        std::vector<int> order(n);
        for (int i = 0; i < n; ++i)
            order[i] = i;
        std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return high[a] - low[a] > high[b] - low[b]; });
        for (int i = 0; i < std::min(3, n); ++i)
            if (std::isfinite(high[order[i]] - low[order[i]]) && high[order[i]] - low[order[i]] > 1e-6)
                busiest.push_back(order[i]);
        std::sort(busiest.begin(), busiest.end());
        for (const int dof : busiest)
            m_list->item(dof)->setCheckState(Qt::Checked);
    }
    m_updating = false;
    m_view->setJoints(busiest);
}

void CurvePanel::followSelection()
{
    // with nothing chosen yet, the curve of the selected link's joint is shown
    if (!m_document || !m_view->joints().empty() || m_document->selectedLink() < 0)
        return;
    const Model& model = m_document->model();
    for (int link = m_document->selectedLink(); link > 0; link = model.links[link].parentLink) {
        const int joint = model.links[link].parentJoint;
        const auto it = std::find(model.dofJoints.begin(), model.dofJoints.end(), joint);
        if (it != model.dofJoints.end()) {
            m_list->item(int(it - model.dofJoints.begin()))->setCheckState(Qt::Checked);
            return;
        }
    }
}

} // namespace marionette::editor

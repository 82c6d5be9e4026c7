// Keyframes and interpolation: values at the keys, C¹ smooth segments, derivatives that match
// the positions, Glaxnimate-style keyframe editing, target slerp; SHA-256 and atomic saves.

#include "testsupport.hpp"

#include <marionette/atomic_file.hpp>
#include <marionette/motion.hpp>
#include <marionette/sha256.hpp>

#include <QtTest>

#include <filesystem>
#include <fstream>

using namespace marionette;

class TestMotion : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void sha256KnownVectors_data();
    void sha256KnownVectors();
    void sha256OfMillionA();
    void atomicSaveReplacesAndLeavesNoTemporary();
    void atomicSaveFailureKeepsOldFile();
    void keysAreHitExactly_data();
    void keysAreHitExactly();
    void smoothIsC1AtTheKeys_data();
    void smoothIsC1AtTheKeys();
    void derivativesMatchPositions_data();
    void derivativesMatchPositions();
    void stepHoldsAndMinimumJerkRests();
    void loopWrapsToTheFirstKey();
    void setKeyframeReplacesOrInserts();
    void taskTargetsInterpolate();
};

namespace {

Eigen::VectorXd vec(std::initializer_list<double> values)
{
    Eigen::VectorXd v(static_cast<int>(values.size()));
    int i = 0;
    for (const double x : values)
        v[i++] = x;
    return v;
}

// four keys on two joints with irregular spacing; every key uses `kind` unless `mixed`
Clip makeClip(Interpolation kind, bool loop = false, bool mixed = false)
{
    Clip clip;
    clip.id = "c";
    clip.name = "c";
    clip.duration = 3.0;
    clip.loop = loop;
    const double times[] = {0.0, 0.7, 1.5, 2.4};
    const Eigen::VectorXd values[] = {vec({0.0, 1.0}), vec({0.5, -0.3}), vec({0.2, 0.4}), vec({-0.4, 0.9})};
    for (int i = 0; i < 4; ++i) {
        Keyframe key;
        key.id = "k" + std::to_string(i + 1);
        key.time = times[i];
        key.q = values[i];
        key.interpolation = kind;
        clip.keyframes.push_back(key);
    }
    if (mixed) {
        clip.keyframes[0].interpolation = Interpolation::Linear;
        clip.keyframes[2].interpolation = Interpolation::MinimumJerk;
    }
    return clip;
}

} // namespace

void TestMotion::sha256KnownVectors_data()
{
    QTest::addColumn<QByteArray>("message");
    QTest::addColumn<QString>("digest");
    // FIPS 180-4 examples and the empty message
    QTest::newRow("empty") << QByteArray("") << "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855";
    QTest::newRow("abc") << QByteArray("abc") << "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad";
    QTest::newRow("448 bits") << QByteArray("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq")
                              << "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1";
    QTest::newRow("896 bits")
        << QByteArray("abcdefghbcdefghicdefghijdefghijkefghijklfghijklmghijklmnhijklmnoijklmnopjklmnopqklmnopqrlmnopqrsmnopqrstnopqrstu")
        << "cf5b16a778af8380036ce59e7b0492370b249b11e8f07a51afac45037afee9d1";
}

void TestMotion::sha256KnownVectors()
{
    QFETCH(QByteArray, message);
    QFETCH(QString, digest);
    QCOMPARE(QString::fromStdString(sha256Hex(std::string_view(message.constData(), message.size()))), digest);
    // the same in pieces of every size
    for (int piece = 1; piece < 70; piece += 13) {
        Sha256 hash;
        for (int i = 0; i < message.size(); i += piece)
            hash.update(message.constData() + i, std::min<int>(piece, message.size() - i));
        const auto bytes = hash.digest();
        QCOMPARE(QString(QByteArray(reinterpret_cast<const char*>(bytes.data()), 32).toHex()), digest);
    }
}

void TestMotion::sha256OfMillionA()
{
    QCOMPARE(QString::fromStdString(sha256Hex(std::string(1000000, 'a'))), QString("cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0"));
}

void TestMotion::atomicSaveReplacesAndLeavesNoTemporary()
{
    QTemporaryDir dir;
    const std::string path = (dir.path() + "/file.txt").toStdString();
    QVERIFY(!writeFileAtomically(path, "first"));
    QVERIFY(!writeFileAtomically(path, "second"));
    QCOMPARE(QString::fromStdString(readWholeFile(path).value()), QString("second"));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1);
}

void TestMotion::atomicSaveFailureKeepsOldFile()
{
    QTemporaryDir dir;
    const std::string path = (dir.path() + "/file.txt").toStdString();
    QVERIFY(!writeFileAtomically(path, "precious"));
    // a folder in the way of the rename: the save fails and the old content stays
    const std::string blocked = (dir.path() + "/folder").toStdString();
    std::filesystem::create_directory(blocked);
    std::ofstream(blocked + "/inside") << "x";
    const auto error = writeFileAtomically(blocked, "new");
    QVERIFY(error);
    QVERIFY(error->file == blocked);
    QCOMPARE(QString::fromStdString(readWholeFile(path).value()), QString("precious"));
    QCOMPARE(QDir(dir.path()).entryList(QDir::Files | QDir::Hidden).size(), 1); // no temporary left
    QVERIFY(writeFileAtomically((dir.path() + "/missing/x.txt").toStdString(), "y"));
}

void TestMotion::keysAreHitExactly_data()
{
    QTest::addColumn<int>("kind");
    QTest::addColumn<bool>("loop");
    for (const Interpolation kind : {Interpolation::Step, Interpolation::Linear, Interpolation::Smooth, Interpolation::MinimumJerk}) {
        QTest::newRow(std::string(toString(kind)).c_str()) << int(kind) << false;
        QTest::newRow((std::string(toString(kind)) + " loop").c_str()) << int(kind) << true;
    }
}

void TestMotion::keysAreHitExactly()
{
    QFETCH(int, kind);
    QFETCH(bool, loop);
    const Clip clip = makeClip(Interpolation(kind), loop);
    for (const Keyframe& key : clip.keyframes) {
        const Eigen::VectorXd q = clip.value(key.time);
        QVERIFY(q == key.q); // bit for bit
    }
    // before the first and after the last key (no loop) the ends hold
    if (!loop)
        QVERIFY(clip.value(2.9) == clip.keyframes.back().q);
}

void TestMotion::smoothIsC1AtTheKeys_data()
{
    QTest::addColumn<bool>("loop");
    QTest::addColumn<bool>("mixed");
    QTest::newRow("smooth") << false << false;
    QTest::newRow("smooth loop") << true << false;
    QTest::newRow("smooth next to linear and minimum jerk") << false << true;
}

void TestMotion::smoothIsC1AtTheKeys()
{
    QFETCH(bool, loop);
    QFETCH(bool, mixed);
    const Clip clip = makeClip(Interpolation::Smooth, loop, mixed);
    const double eps = 1e-7;
    Eigen::VectorXd q, before, after, qBefore, qAfter;
    for (std::size_t k = 0; k < clip.keyframes.size(); ++k) {
        const double t = clip.keyframes[k].time;
        if (!loop && (k == 0 || k + 1 == clip.keyframes.size()))
            continue;
        sampleJointSpace(clip, t - eps, qBefore, &before);
        sampleJointSpace(clip, t + eps, qAfter, &after);
        // continuous position and velocity: the one-sided derivatives agree
        QVERIFY2((qAfter - qBefore).norm() < 1e-5, qPrintable(QString("key %1 position jump").arg(k)));
        QVERIFY2((after - before).norm() < 1e-5, qPrintable(QString("key %1: velocity %2 vs %3").arg(k).arg(before[0]).arg(after[0])));
    }
    // the velocity at a smooth key is not forced to zero (it is a Catmull-Rom tangent)
    if (!mixed) {
        Eigen::VectorXd v;
        sampleJointSpace(clip, clip.keyframes[1].time, q, &v);
        QVERIFY(v.norm() > 0.1);
    }
    // loop: the wrap from the last key to the first is C¹ too
    if (loop) {
        sampleJointSpace(clip, clip.duration - eps, qBefore, &before);
        sampleJointSpace(clip, eps, qAfter, &after);
        QVERIFY((qAfter - qBefore).norm() < 1e-5);
        QVERIFY((after - before).norm() < 1e-5);
    }
}

void TestMotion::derivativesMatchPositions_data()
{
    QTest::addColumn<int>("kind");
    QTest::addColumn<bool>("loop");
    for (const Interpolation kind : {Interpolation::Linear, Interpolation::Smooth, Interpolation::MinimumJerk}) {
        QTest::newRow(std::string(toString(kind)).c_str()) << int(kind) << false;
        QTest::newRow((std::string(toString(kind)) + " loop").c_str()) << int(kind) << true;
    }
}

void TestMotion::derivativesMatchPositions()
{
    QFETCH(int, kind);
    QFETCH(bool, loop);
    const Clip clip = makeClip(Interpolation(kind), loop);
    const double h = 1e-5;
    Eigen::VectorXd q, v, a, qPlus, vPlus, qMinus, vMinus;
    for (double t = 0.05; t < 2.9; t += 0.0731) {
        sampleJointSpace(clip, t, q, &v, &a);
        sampleJointSpace(clip, t + h, qPlus, &vPlus);
        sampleJointSpace(clip, t - h, qMinus, &vMinus);
        bool nearKey = false;
        for (const Keyframe& key : clip.keyframes)
            nearKey = nearKey || std::abs(key.time - t) < 2 * h;
        if (nearKey)
            continue;
        QVERIFY2(((qPlus - qMinus) / (2 * h) - v).norm() < 1e-5, qPrintable(QString("velocity at %1").arg(t)));
        QVERIFY2(((vPlus - vMinus) / (2 * h) - a).norm() < 1e-4, qPrintable(QString("acceleration at %1").arg(t)));
    }
}

void TestMotion::stepHoldsAndMinimumJerkRests()
{
    const Clip step = makeClip(Interpolation::Step);
    QVERIFY(step.value(0.69) == step.keyframes[0].q);
    QVERIFY(step.value(0.71) == step.keyframes[1].q);
    const Clip jerk = makeClip(Interpolation::MinimumJerk);
    Eigen::VectorXd q, v, a;
    sampleJointSpace(jerk, 0.7, q, &v, &a);
    QVERIFY(v.norm() < 1e-12);
    QVERIFY(a.norm() < 1e-12);
    // halfway through a minimum-jerk segment the value is the midpoint
    sampleJointSpace(jerk, 0.35, q);
    QVERIFY((q - 0.5 * (jerk.keyframes[0].q + jerk.keyframes[1].q)).norm() < 1e-12);
    const Profile s = profile(Interpolation::MinimumJerk, 1.0);
    QCOMPARE(s.s, 1.0);
    QCOMPARE(s.ds, 0.0);
}

void TestMotion::loopWrapsToTheFirstKey()
{
    const Clip clip = makeClip(Interpolation::Linear, true);
    // halfway between the last key (2.4 s) and the first key again (3.0 s)
    const Eigen::VectorXd middle = clip.value(2.7);
    QVERIFY((middle - 0.5 * (clip.keyframes.back().q + clip.keyframes.front().q)).norm() < 1e-12);
    QVERIFY(clip.value(3.0) == clip.keyframes.front().q);
    QVERIFY((clip.value(3.0 + 0.35) - clip.value(0.35)).norm() < 1e-12);
}

void TestMotion::setKeyframeReplacesOrInserts()
{
    Clip clip = makeClip(Interpolation::Linear);
    Keyframe& inserted = clip.setKeyframe(1.0, vec({9.0, 9.0}));
    QCOMPARE(QString::fromStdString(inserted.id), QString("k5"));
    QCOMPARE(clip.keyframes.size(), std::size_t(5));
    QVERIFY(clip.value(1.0) == vec({9.0, 9.0}));
    QCOMPARE(clip.keyframes[2].time, 1.0); // kept sorted
    clip.setKeyframe(1.0 + 1e-12, vec({1.0, 2.0}));
    QCOMPARE(clip.keyframes.size(), std::size_t(5)); // same time: replaced
    QVERIFY(clip.value(1.0) == vec({1.0, 2.0}));
}

void TestMotion::taskTargetsInterpolate()
{
    TaskStack reference;
    Task pose;
    pose.id = "hand";
    pose.kind = TaskKind::Pose;
    reference.tasks.push_back(pose);
    Task value;
    value.id = "elbow";
    value.kind = TaskKind::JointValue;
    reference.tasks.push_back(value);
    Clip clip;
    clip.duration = 2.0;
    for (int i = 0; i < 2; ++i) {
        Keyframe key;
        key.id = "k" + std::to_string(i);
        key.time = 2.0 * i;
        key.q = vec({0.0});
        key.interpolation = Interpolation::Linear;
        key.space = InterpolationSpace::Task;
        key.activeTasks = {"elbow", "hand"};
        TaskTarget target;
        target.position = Eigen::Vector3d(i, 0, 0);
        target.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(i * M_PI / 2, Eigen::Vector3d::UnitZ()));
        key.targets["hand"] = target;
        clip.keyframes.push_back(key);
    }
    clip.keyframes[1].activeTasks = {"hand"};
    TaskStack stack = reference;
    applyKeyframes(clip, 1.0, reference, stack);
    QVERIFY((stack.tasks[0].targetPosition - Eigen::Vector3d(0.5, 0, 0)).norm() < 1e-12);
    const Eigen::AngleAxisd turn(stack.tasks[0].targetOrientation);
    QVERIFY(std::abs(turn.angle() - M_PI / 4) < 1e-12); // slerp halfway
    QVERIFY(stack.tasks[1].enabled);                    // the segment's first key decides
    applyKeyframes(clip, 2.0, reference, stack);
    QVERIFY(!stack.tasks[1].enabled);
}

QTEST_GUILESS_MAIN(TestMotion)
#include "test_motion.moc"

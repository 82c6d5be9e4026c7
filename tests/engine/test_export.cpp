// Trajectory exports: golden files for every format, the glTF validated structurally (accessors,
// buffer views, byte lengths, node tree, animation) and against forward kinematics, and the CSV
// read back into a clip that bakes to the same file.
//
// Regenerate the golden files with MARIONETTE_UPDATE_GOLDEN=1 after a deliberate format change.

#include "testsupport.hpp"

#include <marionette/bake.hpp>
#include <marionette/kinematics.hpp>
#include <marionette/project.hpp>
#include <marionette/sha256.hpp>
#include <marionette/trajectory_io.hpp>
#include <marionette/urdf.hpp>

#include <QtTest>

#include <cstring>
#include <fstream>
#include <sstream>

using namespace marionette;
using nlohmann::json;

class TestExport : public QObject {
    Q_OBJECT

private slots:
    void init() { test::failOnUnexpectedWarnings(); }
    void goldenFiles_data();
    void goldenFiles();
    void gltfIsStructurallyValid_data();
    void gltfIsStructurallyValid();
    void csvRoundTrip();
    void csvReaderRejectsBadInput_data();
    void csvReaderRejectsBadInput();
    void writerFollowsExtension();
};

namespace {

std::shared_ptr<const Model> load(const char* robot)
{
    auto loaded = loadUrdfFile(test::robotPath(robot));
    if (!loaded)
        qFatal("%s", loaded.error().message().c_str());
    return loaded->model;
}

Eigen::VectorXd values(const Model& model, const std::vector<std::pair<const char*, double>>& named)
{
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (const auto& [name, value] : named)
        q[model.findDof(name)] = value;
    return q;
}

// A joint-space project needs no solver: its bake is the interpolation itself.
Project jointSpaceProject(const std::string& anchor, const std::vector<Eigen::VectorXd>& keys, double duration,
                          Interpolation kind)
{
    Project project;
    project.robot.sha256 = sha256Hex("golden"); // fixed, so that the golden files do not follow the URDF's bytes
    project.anchorLink = anchor;
    Clip clip;
    clip.id = "clip1";
    clip.name = "golden";
    clip.duration = duration;
    for (std::size_t i = 0; i < keys.size(); ++i) {
        Keyframe& key = clip.setKeyframe(duration * double(i) / double(keys.size() - 1), keys[i]);
        key.interpolation = kind;
    }
    project.clips.push_back(clip);
    return project;
}

BakedClip bake(const Project& project, const Model& model, double rate)
{
    BakeOptions options;
    options.rate = rate;
    auto baked = bakeClip(project, model, project.clips.front(), {}, options);
    if (!baked)
        qFatal("%s", baked.error().message().c_str());
    return baked.value();
}

BakedClip arm7Golden(const Model& model)
{
    const Eigen::VectorXd ready = values(model, {{"joint2", 0.3}, {"joint4", -2.0}, {"joint6", 0.84}});
    const Eigen::VectorXd reach = values(model, {{"joint1", 0.4}, {"joint2", 0.5}, {"joint4", -1.6}, {"joint6", 1.1}, {"joint7", 0.3}});
    return bake(jointSpaceProject("base_link", {ready, reach, ready}, 1.0, Interpolation::Smooth), model, 10.0);
}

BakedClip kidSquat(const Model& model, double rate)
{
    auto squat = [&](double a) {
        return values(model, {{"l_hip_pitch", -a}, {"l_knee", 2 * a}, {"l_ankle_pitch", -a}, {"r_hip_pitch", -a}, {"r_knee", 2 * a}, {"r_ankle_pitch", -a}});
    };
    return bake(jointSpaceProject("l_sole", {squat(0.1), squat(0.6), squat(0.1)}, 2.0, Interpolation::MinimumJerk), model, rate);
}

std::string readBytes(const std::string& path)
{
    std::ifstream in(path, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

bool updateGolden() { return qEnvironmentVariableIsSet("MARIONETTE_UPDATE_GOLDEN"); }

struct Gltf {
    json doc;
    std::string bin;
};

float floatAt(const std::string& bin, std::size_t offset)
{
    float value;
    std::memcpy(&value, bin.data() + offset, 4);
    return value;
}

std::uint32_t wordAt(const std::string& bytes, std::size_t offset)
{
    std::uint32_t value;
    std::memcpy(&value, bytes.data() + offset, 4);
    return value;
}

// Structural validation after the glTF 2.0 specification, section 5; QVERIFY fails the caller.
void validate(const Gltf& gltf, int links)
{
    const json& doc = gltf.doc;
    QCOMPARE(QString::fromStdString(doc["asset"]["version"].get<std::string>()), QString("2.0"));
    QCOMPARE(doc["buffers"].size(), std::size_t(1));
    // the buffer is the .bin file, or the BIN chunk less at most 3 bytes of padding
    QVERIFY(doc["buffers"][0]["byteLength"].get<std::size_t>() <= gltf.bin.size());
    QVERIFY(gltf.bin.size() - doc["buffers"][0]["byteLength"].get<std::size_t>() < 4);
    const std::size_t bufferLength = doc["buffers"][0]["byteLength"];
    for (const json& view : doc["bufferViews"]) {
        QCOMPARE(view["buffer"].get<int>(), 0);
        const std::size_t offset = view.value("byteOffset", std::size_t(0));
        QVERIFY(offset % 4 == 0);
        QVERIFY(offset + view["byteLength"].get<std::size_t>() <= bufferLength);
    }
    const std::map<std::string, int> components = {{"SCALAR", 1}, {"VEC3", 3}, {"VEC4", 4}};
    for (const json& accessor : doc["accessors"]) {
        QCOMPARE(accessor["componentType"].get<int>(), 5126);
        const json& view = doc["bufferViews"].at(accessor["bufferView"].get<std::size_t>());
        const std::size_t bytes = accessor["count"].get<std::size_t>() * components.at(accessor["type"]) * 4 + accessor.value("byteOffset", std::size_t(0));
        QVERIFY(bytes <= view["byteLength"].get<std::size_t>());
        QVERIFY(accessor["count"].get<int>() >= 1);
    }
    // nodes form a tree: every node has at most one parent and the scene roots have none
    std::vector<int> parents(doc["nodes"].size(), 0);
    for (const json& node : doc["nodes"])
        if (node.contains("children"))
            for (const json& c : node["children"])
                ++parents.at(c.get<std::size_t>());
    QVERIFY(std::all_of(parents.begin(), parents.end(), [](int p) { return p <= 1; }));
    QCOMPARE(int(doc["nodes"].size()), links + 1);
    for (const json& root : doc["scenes"][0]["nodes"])
        QCOMPARE(parents.at(root.get<std::size_t>()), 0);
    // the animation: times increase, outputs as many as inputs, unit quaternions, right types
    const json& animation = doc["animations"][0];
    for (const json& channel : animation["channels"]) {
        const json& sampler = animation["samplers"].at(channel["sampler"].get<std::size_t>());
        QCOMPARE(QString::fromStdString(sampler["interpolation"]), QString("LINEAR"));
        const json& input = doc["accessors"].at(sampler["input"].get<std::size_t>());
        const json& output = doc["accessors"].at(sampler["output"].get<std::size_t>());
        QVERIFY(input.contains("min") && input.contains("max"));
        QCOMPARE(QString::fromStdString(input["type"]), QString("SCALAR"));
        QCOMPARE(output["count"].get<int>(), input["count"].get<int>());
        QVERIFY(channel["target"]["node"].get<std::size_t>() < doc["nodes"].size());
        const std::string path = channel["target"]["path"];
        QCOMPARE(QString::fromStdString(output["type"]), QString(path == "rotation" ? "VEC4" : "VEC3"));
        const std::size_t inputOffset = doc["bufferViews"][input["bufferView"].get<std::size_t>()].value("byteOffset", std::size_t(0));
        for (int i = 1; i < input["count"].get<int>(); ++i)
            QVERIFY(floatAt(gltf.bin, inputOffset + 4 * i) > floatAt(gltf.bin, inputOffset + 4 * (i - 1)));
        QCOMPARE(floatAt(gltf.bin, inputOffset), input["min"][0].get<float>());
        if (path == "rotation") {
            const std::size_t offset = doc["bufferViews"][output["bufferView"].get<std::size_t>()].value("byteOffset", std::size_t(0));
            for (int i = 0; i < output["count"].get<int>(); ++i) {
                double norm = 0;
                for (int c = 0; c < 4; ++c)
                    norm += std::pow(floatAt(gltf.bin, offset + 16 * i + 4 * c), 2);
                QVERIFY(std::abs(norm - 1.0) < 1e-5);
            }
        }
    }
}

Gltf parse(const std::vector<OutputFile>& files, bool binary)
{
    Gltf gltf;
    if (!binary) {
        gltf.doc = json::parse(files[0].bytes);
        gltf.bin = files[1].bytes;
        return gltf;
    }
    const std::string& glb = files[0].bytes;
    if (glb.size() < 20 || wordAt(glb, 0) != 0x46546C67 || wordAt(glb, 4) != 2 || wordAt(glb, 8) != glb.size())
        qFatal("bad GLB header");
    const std::uint32_t jsonLength = wordAt(glb, 12);
    if (wordAt(glb, 16) != 0x4E4F534A || jsonLength % 4 != 0)
        qFatal("bad JSON chunk");
    gltf.doc = json::parse(glb.substr(20, jsonLength));
    const std::size_t binHeader = 20 + jsonLength;
    const std::uint32_t binLength = wordAt(glb, binHeader);
    if (wordAt(glb, binHeader + 4) != 0x004E4942 || binLength % 4 != 0 || binHeader + 8 + binLength != glb.size())
        qFatal("bad BIN chunk");
    gltf.bin = glb.substr(binHeader + 8, binLength);
    return gltf;
}

// A node's transform at the animation's frame `frame` (its channels' output, or its rest value).
Eigen::Isometry3d nodeTransform(const Gltf& gltf, int node, int frame)
{
    const json& n = gltf.doc["nodes"][node];
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
    if (n.contains("translation"))
        t = Eigen::Vector3d(n["translation"][0], n["translation"][1], n["translation"][2]);
    if (n.contains("rotation"))
        r = Eigen::Quaterniond(n["rotation"][3].get<double>(), n["rotation"][0].get<double>(), n["rotation"][1].get<double>(), n["rotation"][2].get<double>());
    const json& animation = gltf.doc["animations"][0];
    for (const json& channel : animation["channels"]) {
        if (channel["target"]["node"].get<int>() != node)
            continue;
        const json& output = gltf.doc["accessors"][animation["samplers"][channel["sampler"].get<int>()]["output"].get<int>()];
        const std::size_t offset = gltf.doc["bufferViews"][output["bufferView"].get<int>()].value("byteOffset", std::size_t(0));
        if (channel["target"]["path"] == "translation")
            t = Eigen::Vector3d(floatAt(gltf.bin, offset + 12 * frame), floatAt(gltf.bin, offset + 12 * frame + 4), floatAt(gltf.bin, offset + 12 * frame + 8));
        else
            r = Eigen::Quaterniond(floatAt(gltf.bin, offset + 16 * frame + 12), floatAt(gltf.bin, offset + 16 * frame), floatAt(gltf.bin, offset + 16 * frame + 4),
                                   floatAt(gltf.bin, offset + 16 * frame + 8));
    }
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = t;
    T.linear() = r.normalized().toRotationMatrix();
    return T;
}

} // namespace

void TestExport::goldenFiles_data()
{
    QTest::addColumn<QString>("file");
    QTest::newRow("csv") << "arm7_golden.csv";
    QTest::newRow("ros2 yaml") << "arm7_golden.yaml";
    QTest::newRow("gltf") << "arm7_golden.gltf";
    QTest::newRow("glb") << "arm7_golden.glb";
    QTest::newRow("json") << "arm7_golden.json";
}

void TestExport::goldenFiles()
{
    QFETCH(QString, file);
    const auto model = load("arm7/arm7.urdf");
    const BakedClip baked = arm7Golden(*model);
    QCOMPARE(baked.frameCount(), 11);
    const std::string path = test::testDataPath("golden/") + file.toStdString();
    const TrajectoryWriter* writer = writerForPath(path);
    QVERIFY(writer);
    auto files = writer->encode(path, *model, baked);
    QVERIFY(files);
    // encoding twice gives the same bytes
    auto again = writer->encode(path, *model, baked);
    for (std::size_t i = 0; i < files->size(); ++i)
        QVERIFY((*files)[i].bytes == (*again)[i].bytes);
    for (const OutputFile& out : files.value()) {
        if (updateGolden()) {
            std::ofstream(out.path, std::ios::binary) << out.bytes;
            continue;
        }
        const std::string golden = readBytes(out.path);
        QVERIFY2(!golden.empty(), qPrintable(QString::fromStdString("missing golden file " + out.path)));
        QVERIFY2(golden == out.bytes, qPrintable(QString::fromStdString(out.path + " differs from the golden file")));
    }
    // spot checks a reader would rely on
    const std::string& main = files->front().bytes;
    if (file.endsWith(".csv")) {
        QVERIFY(main.rfind("time,joint1,joint2,joint3,joint4,joint5,joint6,joint7\n0,", 0) == 0);
        const json sidecar = json::parse((*files)[1].bytes);
        QCOMPARE(sidecar["rate_hz"].get<double>(), 10.0);
        QCOMPARE(sidecar["joint_order"].size(), std::size_t(7));
        QCOMPARE(QString::fromStdString(sidecar["urdf_sha256"]), QString::fromStdString(sha256Hex("golden")));
        QCOMPARE(QString::fromStdString(sidecar["units"]["revolute"]), QString("rad"));
    } else if (file.endsWith(".yaml")) {
        QVERIFY(main.find("joint_names: [\"joint1\", ") != std::string::npos);
        QVERIFY(main.find("    velocities: [") != std::string::npos);
        QVERIFY(main.find("    time_from_start:\n      sec: 1\n      nanosec: 0\n") != std::string::npos);
        QVERIFY(main.find("      nanosec: 100000000\n") != std::string::npos);
    } else if (file.endsWith(".json")) {
        const json doc = json::parse(main);
        QCOMPARE(doc["frames"].size(), std::size_t(11));
        QCOMPARE(doc["frames"][10]["t"].get<double>(), 1.0);
    }
}

void TestExport::gltfIsStructurallyValid_data()
{
    QTest::addColumn<bool>("binary");
    QTest::newRow("gltf + bin") << false;
    QTest::newRow("glb") << true;
}

void TestExport::gltfIsStructurallyValid()
{
    QFETCH(bool, binary);
    const auto model = load("kid/kid.urdf");
    const BakedClip baked = kidSquat(*model, 25.0);
    const std::string path = binary ? "/tmp/squat.glb" : "/tmp/squat.gltf";
    auto files = writerForPath(path)->encode(path, *model, baked);
    QVERIFY(files);
    QCOMPARE(files->size(), std::size_t(binary ? 1 : 2));
    if (!binary)
        QCOMPARE(QString::fromStdString(files->at(1).path), QString("/tmp/squat.bin"));
    const Gltf gltf = parse(files.value(), binary);
    validate(gltf, model->linkCount());
    // the torso (root) moves in a squat on an anchored foot: it is animated, and so is every link behind a joint
    const json& channels = gltf.doc["animations"][0]["channels"];
    QCOMPARE(int(channels.size()), 2 * (1 + model->dofCount()));
    // composing the node tree at the last frame gives the links where forward kinematics puts them
    const int frame = baked.frameCount() / 2;
    KinematicsData data(*model);
    forwardKinematics(*model, data, baked.positions.col(frame));
    placeInWorld(*model, data, Anchor{baked.anchorLink, baked.anchorInWorld});
    for (const char* name : {"r_hand", "r_sole", "head"}) {
        int link = model->findLink(name);
        Eigen::Isometry3d composed = Eigen::Isometry3d::Identity();
        for (int l = link; l >= 0; l = model->links[l].parentLink)
            composed = nodeTransform(gltf, 1 + l, frame) * composed;
        QVERIFY2((composed.translation() - data.linkInWorld[link].translation()).norm() < 1e-5, name);
        QVERIFY2((composed.linear() - data.linkInWorld[link].linear()).norm() < 1e-5, name);
    }
    // the left sole is the anchor: it stays at the world origin
    QVERIFY(data.linkInWorld[model->findLink("l_sole")].translation().norm() < 1e-12);
}

void TestExport::csvRoundTrip()
{
    const auto model = load("kid/kid.urdf");
    const BakedClip baked = kidSquat(*model, 100.0);
    auto files = writerForPath("squat.csv")->encode("squat.csv", *model, baked);
    QVERIFY(files);
    std::istringstream in(files->front().bytes);
    auto clip = readCsvClip(in, "squat.csv", *model, Eigen::VectorXd::Zero(model->dofCount()), "imported");
    QVERIFY2(clip, clip ? "" : clip.error().message().c_str());
    QCOMPARE(int(clip->keyframes.size()), baked.frameCount());
    QCOMPARE(clip->duration, 2.0);
    QVERIFY(clip->keyframes[7].space == InterpolationSpace::Joint);
    Project project;
    project.robot.sha256 = baked.urdfSha256;
    project.anchorLink = "l_sole";
    project.clips.push_back(clip.value());
    BakeOptions options;
    options.rate = 100.0;
    options.keepEndVelocities = true; // the imported keys play as written, without easing the ends again
    auto rebaked = bakeClip(project, *model, project.clips.front(), {}, options);
    QVERIFY(rebaked);
    rebaked->clipName = baked.clipName;
    rebaked->clipId = baked.clipId;
    auto again = writerForPath("squat.csv")->encode("squat.csv", *model, rebaked.value());
    QVERIFY(again->front().bytes == files->front().bytes); // byte for byte
}

void TestExport::csvReaderRejectsBadInput_data()
{
    QTest::addColumn<QString>("text");
    QTest::addColumn<QString>("mention");
    QTest::newRow("empty") << "" << "empty file";
    QTest::newRow("no time column") << "t,l_knee\n0,1\n1,2\n" << "line 1: the first column must be 'time'";
    QTest::newRow("unknown joint") << "time,l_kne\n0,1\n1,2\n" << "line 1, column 2: the robot has no movable joint 'l_kne'";
    QTest::newRow("short row") << "time,l_knee\n0,1\n1\n" << "line 3: expected 2 values, found 1";
    QTest::newRow("not a number") << "time,l_knee\n0,1\n1,abc\n" << "line 3, column 2: 'abc' is not a finite number";
    QTest::newRow("nan") << "time,l_knee\n0,nan\n1,1\n" << "line 2, column 2: 'nan' is not a finite number";
    QTest::newRow("time goes back") << "time,l_knee\n0,1\n0,2\n" << "times must start at 0 or later and increase";
    QTest::newRow("one row") << "time,l_knee\n0,1\n" << "at least two rows";
}

void TestExport::csvReaderRejectsBadInput()
{
    QFETCH(QString, text);
    QFETCH(QString, mention);
    const auto model = load("kid/kid.urdf");
    std::istringstream in(text.toStdString());
    auto clip = readCsvClip(in, "bad.csv", *model, Eigen::VectorXd::Zero(model->dofCount()), "c");
    QVERIFY(!clip);
    const QString message = QString::fromStdString(clip.error().message());
    QVERIFY2(message.startsWith("bad.csv: "), qPrintable(message));
    QVERIFY2(message.contains(mention), qPrintable(message));
}

void TestExport::writerFollowsExtension()
{
    QCOMPARE(QString::fromUtf8(writerForPath("a/b.CSV")->name().data()), QString("csv"));
    QCOMPARE(QString::fromUtf8(writerForPath("b.yml")->name().data()), QString("ros2-yaml"));
    QCOMPARE(QString::fromUtf8(writerForPath("b.glb")->name().data()), QString("glb"));
    QVERIFY(!writerForPath("b.txt"));
    QCOMPARE(QString::fromStdString(csvSidecarPath("out/walk.csv")), QString("out/walk.meta.json"));
}

QTEST_GUILESS_MAIN(TestExport)
#include "test_export.moc"

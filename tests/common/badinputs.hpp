#pragma once
// Files that every reader must refuse with a message naming the file, the place and the reason:
// the bad-input table of docs/limits.md as data, shared by the command-line table test and the
// editor's. Each is made from a bundled robot or sample project with one defect put in.

#include "testsupport.hpp"

#include <QByteArray>
#include <QFile>
#include <QString>
#include <QStringList>

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace marionette::test {

struct BadFile {
    const char* name;      // the row's name: class, then the defect
    QString fileName;      // written into a scratch folder; its extension says what reads it
    QByteArray content;
    QStringList mentions;  // what the message must contain besides the file's path: the place, the limit
};

inline QByteArray readSource(const QString& path)
{
    QFile file(path);
    if (!file.open(QIODevice::ReadOnly))
        qFatal("cannot read %s", qPrintable(path));
    return file.readAll();
}

inline QByteArray arm6Urdf() { return readSource(robotsDir() + QStringLiteral("/arm6/arm6.urdf")); }
inline QString arm7UrdfPath() { return robotsDir() + QStringLiteral("/arm7/arm7.urdf"); }

// The arm7 sample project, its robot found by absolute path so the copy loads from anywhere.
inline nlohmann::json arm7Project()
{
    nlohmann::json project = nlohmann::json::parse(readSource(robotsDir() + QStringLiteral("/../resources/projects/arm7_square.marionette")).toStdString());
    project["robot"]["urdf"] = arm7UrdfPath().toStdString();
    return project;
}
inline QByteArray text(const nlohmann::json& json) { return QByteArray::fromStdString(json.dump(1)); }
inline QByteArray compact(const nlohmann::json& json) { return QByteArray::fromStdString(json.dump()); }

// A stack for arm7 with `tasks` copies of a posture task.
inline nlohmann::json arm7Stack(int tasks = 1)
{
    nlohmann::json stack{{"tasks", nlohmann::json::array()}, {"solver", {{"max_iterations", 50}}}};
    for (int i = 0; i < tasks; ++i)
        stack["tasks"].push_back({{"id", "rest" + std::to_string(i)}, {"kind", "posture"}, {"level", 1}});
    return stack;
}

inline QByteArray nested(int depth, const QByteArray& open = "[", const QByteArray& close = "]")
{
    return open.repeated(depth) + close.repeated(depth);
}

// A serial chain of `links` links (revolute joints about z), or a binary tree when `tree`.
inline QByteArray generatedRobot(int links, bool tree)
{
    QByteArray xml = "<?xml version=\"1.0\"?>\n<robot name=\"generated\">\n";
    xml.reserve(links * 260);
    for (int i = 0; i < links; ++i) {
        xml += "  <link name=\"l" + QByteArray::number(i) + "\"><inertial><mass value=\"0.1\"/>"
               "<inertia ixx=\"1e-4\" ixy=\"0\" ixz=\"0\" iyy=\"1e-4\" iyz=\"0\" izz=\"1e-4\"/></inertial></link>\n";
        if (i == 0)
            continue;
        const int parent = tree ? (i - 1) / 2 : i - 1;
        xml += "  <joint name=\"j" + QByteArray::number(i) + "\" type=\"revolute\"><parent link=\"l" + QByteArray::number(parent) +
               "\"/><child link=\"l" + QByteArray::number(i) + "\"/><origin xyz=\"0 0 0.01\"/><axis xyz=\"0 0 1\"/>"
               "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint>\n";
    }
    return xml + "</robot>\n";
}

inline std::vector<BadFile> badFiles()
{
    std::vector<BadFile> rows;
    auto project = [&](const char* name, const nlohmann::json& json, QStringList mentions) {
        rows.push_back({name, QStringLiteral("bad.marionette"), text(json), mentions});
    };
    auto stack = [&](const char* name, const QByteArray& content, QStringList mentions) {
        rows.push_back({name, QStringLiteral("bad_stack.json"), content, mentions});
    };
    auto urdf = [&](const char* name, const QByteArray& content, QStringList mentions) {
        rows.push_back({name, QStringLiteral("bad.urdf"), content, mentions});
    };

    // names that are not UTF-8 (a Latin-1 é)
    urdf("utf8: joint name", arm6Urdf().replace("name=\"joint2\"", "name=\"joint\xE9" "2\""), {"line 74", "not UTF-8", "\\xE9"});
    urdf("utf8: link name", arm6Urdf().replace("\"link3\"", "\"link\xE9" "3\""), {"line", "not UTF-8"});
    urdf("utf8: robot name", arm6Urdf().replace("<robot name=\"", "<robot name=\"\xFF"), {"line", "not UTF-8", "\\xFF"});
    {
        auto json = arm7Project();
        const QByteArray body = text(json).replace("\"square\"", "\"squ\xE1re\"");
        rows.push_back({"utf8: project string", QStringLiteral("bad.marionette"), body, {"line", "column", "UTF-8"}});
    }
    stack("utf8: stack task id", compact(arm7Stack()).replace("rest0", "r\xC3\x28st"), {"line", "column"});

    // frame counts that explode
    {
        auto json = arm7Project();
        json["clips"][0]["speed"] = 1e-300;
        project("frames: clip speed 1e-300", json, {"clips[0].speed", "limit of 10000000 frames"});
    }
    {
        auto json = arm7Project();
        json["clips"][0]["frame_rate_hz"] = 1e12;
        project("frames: clip frame rate 1e12 Hz", json, {"clips[0].frame_rate_hz", "limit of 10000 Hz"});
    }
    {
        auto json = arm7Project();
        json["export"]["rate_hz"] = 1e12;
        project("frames: export rate 1e12 Hz", json, {"export.rate_hz", "limit of 10000 Hz"});
    }
    {
        auto json = arm7Project();
        json["clips"][0]["duration_s"] = 1e300;
        project("frames: clip duration 1e300 s", json, {"clips[0]", "limit of 10000000 frames"});
    }

    // deeply nested JSON
    {
        QByteArray body = text(arm7Project());
        body.insert(body.lastIndexOf('}'), ", \"deep\": " + nested(100000));
        rows.push_back({"nesting: project 100000 deep", QStringLiteral("bad.marionette"), body, {"line", "column", "nested more than 128"}});
    }
    {
        QByteArray body = text(arm7Project());
        body.insert(body.lastIndexOf('}'), ", \"deep\": " + nested(50000, "{\"a\":", "}").replace("{\"a\":}", "{\"a\":1}"));
        rows.push_back({"nesting: project objects 50000 deep", QStringLiteral("bad.marionette"), body, {"line", "nested more than 128"}});
    }
    stack("nesting: stack 50000 deep", nested(50000), {"line 1, column 129", "nested more than 128"});

    // huge stacks
    stack("stack: 100000 tasks", compact(arm7Stack(100000)), {"tasks", "limit of 1000"});
    stack("stack: 1001 tasks", compact(arm7Stack(1001)), {"tasks", "1001 tasks"});
    {
        auto json = arm7Project();
        for (int i = 0; i < 1001; ++i)
            json["stack"]["tasks"].push_back({{"id", "extra" + std::to_string(i)}, {"kind", "posture"}, {"level", 3}});
        project("stack: project with 1001 more tasks", json, {"stack.tasks", "limit of 1000"});
    }

    // a member of the wrong type (found by the fuzz runner: nlohmann's value() threw)
    {
        auto json = arm7Stack();
        json["tasks"].push_back({{"id", "balance"}, {"kind", "center_of_mass"}, {"level", 1}, {"axes", {{"select", 0.0}}},
                                 {"target", {{"position", {0.0, 0.0, 0.0}}}}});
        stack("type: axis selection given as a number", compact(json), {"axes.select", "expected \"all\""});
    }

    // numbers that wrap or overflow
    {
        auto json = arm7Stack();
        json["solver"]["max_iterations"] = 2147483648u;
        stack("wrap: max_iterations 2^31", compact(json), {"solver.max_iterations", "100000000"});
    }
    stack("wrap: max_iterations 2^64 + 1", compact(arm7Stack()).replace("\"max_iterations\":50", "\"max_iterations\":18446744073709551617"),
          {"solver.max_iterations"});
    {
        auto json = arm7Stack();
        json["tasks"][0]["level"] = 4294967297u;
        stack("wrap: task level 2^32 + 1", compact(json), {"tasks[0].level"});
    }
    {
        auto json = arm7Project();
        json["stack"]["solver"]["max_iterations"] = 2147483648u;
        project("wrap: project max_iterations 2^31", json, {"stack.solver.max_iterations"});
    }
    stack("overflow: 1e999 in a stack", compact(arm7Stack()).replace("\"max_iterations\":50", "\"max_iterations\":1e999"),
          {"line 1", "column", "1e999", "solver.max_iterations"});
    {
        QByteArray body = text(arm7Project());
        body.replace("\"duration_s\": 11.0", "\"duration_s\": 1e999");
        rows.push_back({"overflow: 1e999 in a project", QStringLiteral("bad.marionette"), body, {"line", "column", "1e999", "clips[0].duration_s"}});
    }

    // silent acceptance
    {
        QByteArray body = text(arm7Project());
        body.insert(body.lastIndexOf('}'), ", \"clips\": []");
        rows.push_back({"silent: clips given twice", QStringLiteral("bad.marionette"), body, {"line", "column", "'clips' appears twice"}});
    }
    stack("silent: a task key given twice", compact(arm7Stack()).replace("\"kind\":\"posture\"", "\"kind\":\"posture\",\"kind\":\"posture\""),
          {"line 1", "tasks[0].kind", "appears twice"});
    {
        auto json = arm7Project();
        json["clips"][0]["keyframes"][1]["joints"]["elbow_typo"] = 0.5;
        project("silent: unknown joint in a keyframe", json, {"clips[0].keyframes[1].joints.elbow_typo", "no joint 'elbow_typo'"});
    }

    // malformed files
    urdf("malformed: truncated URDF", arm6Urdf().left(2000), {"line", "XML"});
    urdf("malformed: empty URDF", QByteArray(), {"XML"});
    urdf("malformed: 1e999 in an origin", arm6Urdf().replace("<origin xyz=\"0 0 0.1", "<origin xyz=\"1e999 0 0.1"), {"line", "not a finite number"});
    {
        // cut at the end of a line past the middle, so that the cut never falls inside a string
        // (the project holds the robot's absolute path, whose length depends on the checkout)
        const QByteArray body = text(arm7Project());
        rows.push_back({"malformed: truncated project", QStringLiteral("bad.marionette"), body.left(body.indexOf('\n', body.size() / 2)),
                        {"line", "column", "ends too early"}});
    }
    stack("malformed: truncated stack", compact(arm7Stack()).chopped(3), {"line 1", "column"});
    return rows;
}

} // namespace marionette::test

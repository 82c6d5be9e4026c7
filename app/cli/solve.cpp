// marionette-cli solve: solves a whole-body task stack and prints the configuration and report.

#include "arguments.hpp"
#include "commands.hpp"

#include <marionette/solver.hpp>
#include <marionette/stack_json.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace marionette::cli {

namespace {

// POSE.json: {"joint name": value, ...} in rad or m; joints left out start at 0
Result<Eigen::VectorXd> readPose(const Model& model, const std::string& path)
{
    auto read = readJsonFile(path);
    if (!read)
        return read.error();
    const nlohmann::json& json = read.value();
    if (!json.is_object())
        return Error{path, "", "expected {\"joint name\": value, ...}"};
    Eigen::VectorXd q = Eigen::VectorXd::Zero(model.dofCount());
    for (auto it = json.begin(); it != json.end(); ++it) {
        const int dof = model.findDof(it.key());
        if (dof < 0)
            return Error{path, it.key(), model.findJoint(it.key()) < 0 ? "unknown joint" : "not a degree of freedom (fixed or mimic joint)"};
        if (!it.value().is_number() || !std::isfinite(it.value().get<double>()))
            return Error{path, it.key(), "expected a finite number (rad or m)"};
        q[dof] = it.value().get<double>();
    }
    return q;
}

std::string format(double value, int precision = 9)
{
    std::ostringstream text;
    text << std::setprecision(precision) << value;
    return text.str();
}

} // namespace

int runSolve(const Arguments& args)
{
    ArgumentParser parser("marionette-cli solve",
                          "marionette-cli solve ROBOT.urdf STACK.json [--from POSE.json] [--json] [--package-path DIR]...\n\n"
                          "Solves the whole-body task stack (docs/stack-format.md) from the zero pose or from POSE.json\n"
                          "({\"joint name\": value, ...}, rad or m) and prints the configuration (every movable joint,\n"
                          "mimic joints included, rad or m), each task's residual and each level's rank and rank defect.\n"
                          "Exit status: 0 converged or closest reachable (also when joint limits hold a task back),\n"
                          "1 budget exhausted, 2 bad input.");
    parser.addOption("--from", "start configuration, {\"joint name\": value, ...}", "POSE.json");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    parser.addFlag("--json", "print one JSON object instead of text");
    if (const auto done = parser.parseCommand(args, 2, "ROBOT.urdf and STACK.json"))
        return *done;
    UrdfOptions urdfOptions;
    urdfOptions.packagePaths = parser.values("--package-path");
    const auto loaded = loadUrdfFile(parser.positionals()[0], urdfOptions);
    if (!loaded) {
        std::cerr << "marionette-cli solve: " << loaded.error().message() << "\n";
        return 2;
    }
    const auto model = loaded->model;
    const std::string stackPath = parser.positionals()[1];
    const auto document = readStackFile(*model, stackPath);
    if (!document) {
        std::cerr << "marionette-cli solve: " << document.error().message() << "\n";
        return 2;
    }
    Eigen::VectorXd seed = Eigen::VectorXd::Zero(model->dofCount());
    if (const auto from = parser.value("--from")) {
        const auto pose = readPose(*model, *from);
        if (!pose) {
            std::cerr << "marionette-cli solve: " << pose.error().message() << "\n";
            return 2;
        }
        seed = *pose;
    }

    Solver solver(model);
    const auto solved = solver.solve(document->stack, seed, document->options);
    if (!solved) {
        Error error = solved.error();
        error.file = stackPath;
        std::cerr << "marionette-cli solve: " << error.message() << "\n";
        return 2;
    }
    const SolveResult& result = *solved;
    const int exitCode = result.status == SolveStatus::BudgetExhausted ? 1 : 0;

    // every movable joint, mimics resolved, in file order
    KinematicsData data(*model);
    forwardKinematics(*model, data, result.q);
    auto kindOf = [&](const std::string& id) -> std::string {
        const Task* task = document->stack.find(id);
        return task ? std::string(toString(task->kind)) : std::string(toString(TaskKind::LoopClosure));
    };

    if (parser.has("--json")) {
        nlohmann::json json;
        json["robot"] = model->name;
        json["stack"] = stackPath;
        json["status"] = std::string(toString(result.status));
        json["iterations"] = result.iterations;
        json["time_ms"] = result.timeMs;
        nlohmann::json configuration = nlohmann::json::object();
        for (std::size_t j = 0; j < model->joints.size(); ++j)
            if (model->joints[j].movable())
                configuration[model->joints[j].name] = data.jointValues[j];
        json["configuration"] = configuration;
        json["tasks"] = nlohmann::json::array();
        for (const TaskReport& task : result.tasks)
            json["tasks"].push_back({{"id", task.id}, {"kind", kindOf(task.id)}, {"level", task.level}, {"residual", task.residual}});
        json["levels"] = nlohmann::json::array();
        for (const LevelReport& level : result.levels)
            json["levels"].push_back({{"level", level.level}, {"rows", level.rows}, {"rank", level.rank}, {"rank_defect", level.rankDefect}});
        json["units"] = {{"length", "m"}, {"angle", "rad"}};
        std::cout << json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return exitCode;
    }

    std::cout << "robot '" << model->name << "', stack " << stackPath << "\n"
              << "status: " << toString(result.status) << ", " << result.iterations << " iterations, " << format(result.timeMs, 3) << " ms\n\n"
              << "configuration (rad or m):\n";
    for (std::size_t j = 0; j < model->joints.size(); ++j) {
        const Joint& joint = model->joints[j];
        if (!joint.movable())
            continue;
        std::string name = joint.name;
        name.resize(std::max<std::size_t>(name.size() + 1, 24), ' ');
        std::cout << "  " << name << format(data.jointValues[j]) << (joint.isMimic() ? "  (mimic)" : "") << "\n";
    }
    std::cout << "\ntasks (residual in m, rad, or both for poses):\n";
    for (const TaskReport& task : result.tasks) {
        std::string id = task.id;
        id.resize(std::max<std::size_t>(id.size() + 1, 24), ' ');
        std::cout << "  " << id << "level " << task.level << "  " << kindOf(task.id) << "  residual " << format(task.residual, 3) << "\n";
    }
    std::cout << "\nlevels (0 = loop closures):\n";
    for (const LevelReport& level : result.levels)
        std::cout << "  level " << level.level << ": " << level.rows << " rows, rank " << level.rank << ", rank defect " << format(level.rankDefect, 3)
                  << "\n";
    return exitCode;
}

} // namespace marionette::cli

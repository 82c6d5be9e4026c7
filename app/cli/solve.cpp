// marionette-cli solve: solves a whole-body task stack and prints the configuration and report.

#include "arguments.hpp"
#include "commands.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/setup.hpp>
#include <marionette/solver.hpp>
#include <marionette/stack_json.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#ifdef MARIONETTE_HAVE_MESHES
#include <marionette/render/meshpoints.hpp>
#endif

#include <cmath>
#include <limits>
#include <optional>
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
                          "marionette-cli solve ROBOT.urdf STACK.json [--from POSE.json] [--timeout-ms MS] [--max-iterations N] [--json]\n"
                          "                     [--package-path DIR]...\n\n"
                          "Solves the whole-body task stack (docs/stack-format.md) from its rest pose (the first posture\n"
                          "task's; the zero pose when it has none) or from POSE.json\n"
                          "({\"joint name\": value, ...}, rad or m) and prints the configuration (every movable joint,\n"
                          "mimic joints included, rad or m), each task's residual and each level's rank and rank defect.\n"
                          "Exit status: 0 converged or closest reachable (also when joint limits hold a task back),\n"
                          "1 budget exhausted (the best configuration found is printed, and why the budget ran out),\n"
                          "2 bad input.");
    parser.addOption("--from", "start configuration, {\"joint name\": value, ...}", "POSE.json");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    parser.addFlag("--collisions", "also report the closest pair of links (self-collision model from the URDF's geometry)");
    parser.addFlag("--avoid", "keep every checked pair of links at least the margin apart, above the stack (implies --collisions; a stack with \"self_collision\": {\"avoid\": true} asks for it too)");
    parser.addOption("--margin", "the avoidance margin, m (default: the stack's self_collision.margin_m, else 0.01)", "M");
    parser.addOption("--timeout-ms", "time budget of the solve, ms (overrides the stack's time_budget_ms)", "MS");
    parser.addOption("--max-iterations", "iteration budget (overrides the stack's max_iterations)", "N");
    parser.addFlag("--json", "print one JSON object instead of text");
    if (const auto done = parser.parseCommand(args, 2, "ROBOT.urdf and STACK.json"))
        return *done;
    const auto timeout = parser.number("--timeout-ms", -1.0);
    const auto iterations = parser.number("--max-iterations", -1.0);
    if (!timeout || !iterations) {
        std::cerr << "marionette-cli solve: " << parser.error() << "\n";
        return 2;
    }
    if (parser.value("--timeout-ms") && !(*timeout > 0.0 && *timeout <= 8.64e7)) {
        std::cerr << "marionette-cli solve: option '--timeout-ms' must lie between 0 and 86400000 ms (a day)\n";
        return 2;
    }
    if (parser.value("--max-iterations") && !(*iterations >= 0.0 && *iterations <= 1e6 && std::floor(*iterations) == *iterations)) {
        std::cerr << "marionette-cli solve: option '--max-iterations' must be a whole number from 0 to 1000000\n";
        return 2;
    }
    const auto margin = parser.number("--margin", 0.01);
    if (!margin || !(*margin > 0.0) || *margin >= 0.05) {
        std::cerr << "marionette-cli solve: " << (margin ? "option '--margin' must lie between 0 and 0.05 m" : parser.error()) << "\n";
        return 2;
    }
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
    // the stack's own self_collision member, which --avoid and --margin override
    const bool avoid = parser.has("--avoid") || (document->selfCollision && document->selfCollision->avoid);
    const bool collisions = parser.has("--collisions") || avoid;
    AvoidanceSettings avoidance;
    if (document->selfCollision) {
        avoidance.margin = document->selfCollision->margin;
        avoidance.influence = document->selfCollision->influence;
    }
    if (parser.value("--margin")) {
        avoidance.margin = *margin;
        avoidance.influence = std::max(avoidance.influence, 2 * *margin);
    }
    if (avoid)
        avoidance.supportLinks = supportLinksOf(detectRoles(*model)); // a standing robot's feet stay above the constraints
    SolverOptions options = document->options;
    if (parser.value("--timeout-ms"))
        options.timeBudgetMs = *timeout;
    if (parser.value("--max-iterations"))
        options.maxIterations = int(*iterations);
    // the stack's rest pose (where its author says the robot rests: the setup's targets are met
    // there), else the zero pose
    const Task* rest = document->stack.restPoseTask(model->dofCount());
    Eigen::VectorXd seed = rest ? model->clamp(rest->restPose) : Eigen::VectorXd::Zero(model->dofCount());
    if (const auto from = parser.value("--from")) {
        const auto pose = readPose(*model, *from);
        if (!pose) {
            std::cerr << "marionette-cli solve: " << pose.error().message() << "\n";
            return 2;
        }
        seed = *pose;
    }

    // the collision model, and a solver that avoids self-collisions when asked
    std::shared_ptr<const CollisionModel> collision;
    if (collisions) {
        CollisionBuildOptions build;
#ifdef MARIONETTE_HAVE_MESHES
        build.readMesh = render::meshPointsReader();
#endif
        auto built = buildCollisionModel(*model, build);
        if (!built) {
            std::cerr << "marionette-cli solve: " << built.error().message() << "\n";
            return 2;
        }
        for (const Warning& warning : built->warnings)
            std::cerr << "warning: " << warning.message() << "\n";
        collision = std::make_shared<const CollisionModel>(std::move(built.value()));
    }
    std::optional<AvoidingSolver> avoiding;
    Solver solver(model);
    if (avoid)
        avoiding.emplace(model, collision, avoidance);
    const auto solved = avoiding ? avoiding->solve(document->stack, seed, options) : solver.solve(document->stack, seed, options);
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
    ClosestPair closest;
    std::string closestName;
    if (collision) {
        CollisionData workspace(*collision);
        KinematicsData scratch(*model);
        closest = closestPair(*model, *collision, scratch, workspace, result.q, std::numeric_limits<double>::infinity());
        if (closest.first >= 0)
            closestName = model->links[closest.first].name + " / " + model->links[closest.second].name;
    }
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
        if (!result.note.empty())
            json["note"] = result.note;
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
        if (collision)
            json["self_collision"] = {{"closest_pair", closestName},
                                      {"distance_m", closest.first >= 0 ? nlohmann::json(closest.distance) : nlohmann::json()},
                                      {"checked_pairs", collision->enabledPairCount()},
                                      {"avoidance", avoid},
                                      {"margin_m", avoidance.margin}};
        json["units"] = {{"length", "m"}, {"angle", "rad"}};
        std::cout << json.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
        return exitCode;
    }

    std::cout << "robot '" << model->name << "', stack " << stackPath << "\n"
              << "status: " << toString(result.status) << ", " << result.iterations << " iterations, " << format(result.timeMs, 3) << " ms\n"
              << (result.note.empty() ? std::string() : "  " + result.note + "\n") << "\n"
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
    if (collision) {
        std::cout << "\nself-collision (" << collision->enabledPairCount() << " checked pairs" << (avoiding ? ", avoided with a margin of " + format(avoidance.margin, 3) + " m" : std::string()) << "):\n";
        if (closest.first >= 0)
            std::cout << "  closest pair " << closestName << ": " << format(closest.distance, 4) << " m" << (closest.distance <= 0 ? "  IN CONTACT" : "") << "\n";
        else
            std::cout << "  no checked pair\n";
    }
    return exitCode;
}

} // namespace marionette::cli

// marionette-cli check: is every clip of a project feasible for the robot?

#include "arguments.hpp"
#include "commands.hpp"
#include "motion_cli.hpp"

#include <marionette/avoidance.hpp>
#include <marionette/bake.hpp>
#include <marionette/collision.hpp>
#include <marionette/feasibility.hpp>
#include <marionette/solver.hpp>

#include <nlohmann/json.hpp>

#ifdef MARIONETTE_HAVE_MESHES
#include <marionette/render/meshpoints.hpp>
#endif

#include <chrono>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>

namespace marionette::cli {

int runCheck(const Arguments& args)
{
    const std::string command = "marionette-cli check";
    ArgumentParser parser(command, "marionette-cli check PROJECT [--clip NAME] [--fix-timing [-o FIXED.marionette]] [--json]\n\n"
                                   "Bakes each clip (or the one named) and checks every frame: joint position, velocity and\n"
                                   "acceleration limits, the centre of mass over the support polygon of the pinned feet, loop\n"
                                   "closures, task residuals and self-collisions (checked link pairs in contact: the pair, the\n"
                                   "interval and the smallest distance). Exit status 0 when feasible, 1 when not, 2 on bad input.\n"
                                   "--fix-timing slows a clip down uniformly until its velocities and accelerations fit, and\n"
                                   "says by what factor; -o saves the project with the slower clips.");
    parser.addOption("--clip", "check only this clip, by id or name", "NAME");
    parser.addOption("--rate", "samples per second (default: the project's export rate)", "HZ");
    parser.addFlag("--fix-timing", "scale time uniformly so that velocity and acceleration limits hold");
    parser.addOption("-o", "with --fix-timing: save the fixed project here", "FIXED");
    parser.addFlag("--keep-end-velocities", "check the clip with its own end velocities, as 'bake --keep-end-velocities' writes it");
    parser.addFlag("--no-collisions", "leave out the self-collision check");
    parser.addFlag("--json", "print one JSON object instead of text");
    addProjectOptions(parser);
    if (const auto done = parser.parseCommand(args, 1, "one project file"))
        return *done;
    if (parser.has("-o") && !parser.has("--fix-timing")) {
        std::cerr << command << ": -o only makes sense with --fix-timing\n";
        return 2;
    }
    const auto rate = parser.number("--rate", 0.0);
    if (!rate || (parser.has("--rate") && !(*rate > 0.0))) { // 0 is no rate: only leaving --rate out means the project's
        std::cerr << command << ": " << (rate ? "option '--rate' must be a positive number of hertz, got '" + *parser.value("--rate") + "'" : parser.error()) << "\n";
        return 2;
    }
    auto loaded = loadProjectForCli(command, parser, parser.positionals().front());
    if (!loaded)
        return 2;
    Project& project = loaded->project;
    const Model& model = *loaded->model;
    std::vector<Clip*> clips;
    if (const auto name = parser.value("--clip")) {
        Clip* clip = project.findClip(*name);
        if (!clip) {
            std::cerr << command << ": " << loaded->path << ": no clip named '" << *name << "'\n";
            return 2;
        }
        clips.push_back(clip);
    } else {
        for (Clip& clip : project.clips)
            clips.push_back(&clip);
    }
    if (clips.empty()) {
        std::cerr << command << ": " << loaded->path << ": the project has no clip\n";
        return 2;
    }

    // the collision model: its pair analysis runs a few thousand configurations, with progress
    std::shared_ptr<const CollisionModel> collision;
    if (!parser.has("--no-collisions")) {
        CollisionBuildOptions build;
#ifdef MARIONETTE_HAVE_MESHES
        build.readMesh = render::meshPointsReader();
#endif
        const auto start = std::chrono::steady_clock::now();
        bool reported = false;
        build.progress = [&](int done, int total) {
            if (std::chrono::steady_clock::now() - start < std::chrono::seconds(1) || (done % 100 != 0 && done < total))
                return;
            reported = true;
            std::cerr << "\ranalysing link pairs: " << done << "/" << total << " configurations" << std::flush;
        };
        std::vector<Warning> warnings;
        auto built = projectCollisionModel(project, model, loaded->path, build, warnings);
        if (reported)
            std::cerr << "\n";
        for (const Warning& warning : warnings)
            std::cerr << "warning: " << warning.message() << "\n";
        if (built)
            collision = std::make_shared<const CollisionModel>(std::move(built.value()));
        else
            std::cerr << "warning: self-collisions not checked: " << built.error().message() << "\n";
    }
    const CollisionModel* collisionModel = collision.get();

    Solver solver(loaded->model);
    std::optional<AvoidingSolver> avoiding;
    if (collision && project.collision.avoid)
        avoiding.emplace(loaded->model, collision, avoidanceSettingsOf(project, *loaded->model));
    const SolveFunction solve = avoiding ? avoidingSolverFunction(*avoiding) : solverFunction(solver);
    BakeOptions options;
    options.rate = *rate;
    options.keepEndVelocities = parser.has("--keep-end-velocities");
    bool allFeasible = true;
    nlohmann::json reports = nlohmann::json::array();
    std::ostringstream text;
    for (Clip* clip : clips) {
        auto baked = bakeClip(project, model, *clip, solve, options);
        if (!baked) {
            std::cerr << command << ": " << loaded->path << ": " << baked.error().message() << "\n";
            return 2;
        }
        FeasibilityReport report = checkFeasibility(project, model, baked.value(), collisionModel);
        nlohmann::json json = reportToJson(report);
        text << reportToText(report);
        if (parser.has("--fix-timing") && report.timingFactor > 1.0) {
            const double speedBefore = clip->speed;
            auto fixed = fixTiming(project, model, *clip, solve, options);
            if (!fixed) {
                std::cerr << command << ": " << loaded->path << ": " << fixed.error().message() << "\n";
                return 2;
            }
            report = checkFeasibility(project, model, fixed->baked, collisionModel);
            std::ostringstream factor;
            factor << std::setprecision(6) << fixed->factor;
            text << "  timing fix: time scaled by " << factor.str() << " (speed " << speedBefore << " → " << clip->speed << ", "
                 << std::setprecision(6) << fixed->baked.duration() << " s)\n"
                 << "  after the fix: " << reportToText(report);
            json = reportToJson(report);
            json["timing_fix"] = {{"factor", fixed->factor}, {"speed_before", speedBefore}, {"speed_after", clip->speed}};
        }
        allFeasible = allFeasible && report.feasible();
        reports.push_back(json);
    }
    if (const auto out = parser.value("-o")) {
        if (auto error = saveProject(*out, model, project)) {
            std::cerr << command << ": " << error->message() << "\n";
            return 2;
        }
        text << "saved the fixed project to " << *out << "\n";
    }
    if (parser.has("--json"))
        std::cout << nlohmann::json{{"project", loaded->path}, {"feasible", allFeasible}, {"clips", reports}}.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
    else
        std::cout << text.str() << (allFeasible ? "feasible\n" : "NOT feasible\n");
    return allFeasible ? 0 : 1;
}

} // namespace marionette::cli

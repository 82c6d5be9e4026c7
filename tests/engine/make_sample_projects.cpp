// Writes the shipped sample projects into a folder (resources/projects/), after checking that
// each one bakes feasible. Run: make_sample_projects /path/to/resources/projects

#include "sample_projects.hpp"

#include <marionette/collision.hpp>
#include <marionette/feasibility.hpp>

#include <cstdio>
#include <filesystem>

using namespace marionette;

int main(int argc, char** argv)
{
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_sample_projects OUTPUT_FOLDER\n");
        return 2;
    }
    const std::string folder = std::filesystem::absolute(argv[1]).lexically_normal().string();
    const std::pair<const char*, samples::Sample (*)(const std::string&, const std::string&)> all[] = {
        {"kid_wave", samples::kidWave}, {"kid_squat", samples::kidSquat}, {"kid_kick", samples::kidKick}, {"arm7_square", samples::arm7Square},
        {"kid_hug", samples::kidHug}};
    int status = 0;
    for (const auto& [name, build] : all) {
        const std::string path = folder + "/" + name + ".marionette";
        const samples::Sample sample = build(MARIONETTE_ROBOTS_DIR, path);
        Solver solver(sample.model);
        // the bundled robots' geometry is boxes, cylinders and spheres: no mesh reader needed
        std::vector<Warning> warnings;
        auto collision = projectCollisionModel(sample.project, *sample.model, path, {}, warnings);
        if (!collision) {
            std::fprintf(stderr, "%s: %s\n", name, collision.error().message().c_str());
            return 1;
        }
        for (const Clip& clip : sample.project.clips) {
            auto baked = bakeClip(sample.project, *sample.model, clip, solverFunction(solver));
            if (!baked) {
                std::fprintf(stderr, "%s: %s\n", name, baked.error().message().c_str());
                return 1;
            }
            const FeasibilityReport report = checkFeasibility(sample.project, *sample.model, baked.value(), &collision.value());
            std::printf("%s", reportToText(report).c_str());
            if (!report.feasible())
                status = 1;
        }
        if (auto error = saveProject(path, *sample.model, sample.project)) {
            std::fprintf(stderr, "%s\n", error->message().c_str());
            return 1;
        }
        std::printf("wrote %s\n", path.c_str());
    }
    return status;
}

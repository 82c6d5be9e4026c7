// Exporting a clip: one bake, one writer.

#include "marionette/export.hpp"

#include "marionette/atomic_file.hpp"
#include "marionette/avoidance.hpp"
#include "marionette/solver.hpp"
#include "marionette/trajectory_io.hpp"

#include <chrono>
#include <optional>

namespace marionette {

Result<ExportSummary> exportClip(const Project& project, const std::shared_ptr<const Model>& model, const Clip& clip, const std::string& path,
                                 const BakeOptions& options, const std::shared_ptr<const CollisionModel>& collision)
{
    const TrajectoryWriter* writer = writerForPath(path);
    if (!writer)
        return Error{path, "", "unknown trajectory format: use .csv, .yaml, .gltf, .glb or .json"};
    const auto start = std::chrono::steady_clock::now();
    Solver solver(model);
    std::optional<AvoidingSolver> avoiding;
    if (collision && project.collision.avoid)
        avoiding.emplace(model, collision, avoidanceSettingsOf(project, *model));
    auto baked = bakeClip(project, *model, clip, avoiding ? avoidingSolverFunction(*avoiding) : solverFunction(solver), options);
    if (!baked)
        return baked.error();
    auto files = writer->encode(path, *model, baked.value());
    if (!files)
        return files.error();
    ExportSummary summary;
    // every file is encoded before the first is written, so a failed encoding writes nothing
    // and replaced together, so a CSV never goes with the previous save's .meta.json
    std::vector<FileContents> contents;
    for (const OutputFile& file : files.value())
        contents.push_back(FileContents{file.path, file.bytes});
    if (auto error = writeFilesAtomically(contents))
        return *error;
    for (const OutputFile& file : files.value())
        summary.files.push_back(file.path);
    summary.report = checkFeasibility(project, *model, baked.value(), collision.get());
    summary.worstResidual = baked->worstResidual(project, &summary.worstTask);
    summary.baked = std::move(baked.value());
    summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return summary;
}

} // namespace marionette

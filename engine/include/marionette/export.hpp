#pragma once
// Exporting a clip: bake it (bake.hpp) and write the trajectory in the format the file's
// extension names (trajectory_io.hpp). The command line's `bake` and the editor's export dialog
// both go through exportClip, so the same settings give the same bytes.

#include "marionette/bake.hpp"
#include "marionette/feasibility.hpp"
#include "marionette/model.hpp"
#include "marionette/project.hpp"
#include "marionette/result.hpp"

#include <memory>
#include <string>
#include <vector>

namespace marionette {

struct ExportSummary {
    BakedClip baked;                 // the frames written
    std::vector<std::string> files;  // every file written, the main one first
    FeasibilityReport report;        // of the frames written
    double worstResidual = 0.0;      // m or rad, of any checked task over the frames written
    std::string worstTask;
    double seconds = 0.0;            // wall-clock time of baking and writing
};

struct CollisionModel;

// Bakes `clip` with `options` (rate, range, progress, cancel) and saves the trajectory at `path`
// atomically. Errors name the clip or the file and the reason; nothing is written on failure.
// With a collision model the report includes self-collisions (written anyway: export warns, it
// does not refuse), and the project's `collision.avoid` makes the bake avoid them.
Result<ExportSummary> exportClip(const Project& project, const std::shared_ptr<const Model>& model, const Clip& clip, const std::string& path,
                                 const BakeOptions& options = {}, const std::shared_ptr<const CollisionModel>& collision = nullptr);

} // namespace marionette

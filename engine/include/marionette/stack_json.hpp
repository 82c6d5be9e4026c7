#pragma once
// The task stack as JSON (documented in docs/stack-format.md): tasks refer to links and joints
// by name and to each other by stable id, so a stack survives a URDF whose indices changed.
// The `marionette-cli solve` stack file and the project file (its "stack" member) share it.

#include "marionette/model.hpp"
#include "marionette/result.hpp"
#include "marionette/solver.hpp"
#include "marionette/tasks.hpp"

#include <nlohmann/json_fwd.hpp>
#include <optional>
#include <string>

namespace marionette {

// Self-collision avoidance as a stack file asks for it: an inequality above every task that keeps
// each checked link pair at least `margin` apart, acting on pairs closer than `influence`.
struct SelfCollisionOptions {
    bool avoid = true;
    double margin = 0.01;    // m, in (0, 0.05)
    double influence = 0.05; // m, > margin
};

struct StackDocument {
    TaskStack stack;
    SolverOptions options; // locked joints, joint weights, soft limits, tolerance, budgets
    // the stack file's "self_collision" member; none when it has none (in a project, the
    // project's "collision" member holds these settings instead)
    std::optional<SelfCollisionOptions> selfCollision;
};

// The JSON document in a file; the error names the file and, for bad JSON, the byte.
Result<nlohmann::json> readJsonFile(const std::string& path);

// Writes {"tasks": [...], "solver": {...}} with names, never indices.
nlohmann::json stackToJson(const Model& model, const StackDocument& document);

// Reads what stackToJson writes. Errors name `file`, the JSON path below `jsonPath`
// (e.g. "stack.tasks[3].target.position") and the reason; nothing is returned half-read.
Result<StackDocument> stackFromJson(const Model& model, const nlohmann::json& json, const std::string& file,
                                    const std::string& jsonPath = "");

// Reads a stack file (UTF-8 JSON, what stackToJson writes); errors name the file as above, and the
// byte offset for text that is not JSON.
Result<StackDocument> readStackFile(const Model& model, const std::string& path);

} // namespace marionette

#pragma once
// One query line of `marionette-cli ik`: parsed and checked into a target and a seed, or the
// reason it is malformed, naming the field. Kept apart from the command so it can be fuzzed.

#include <marionette/chain_ik.hpp>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include <string>
#include <variant>

namespace marionette::cli {

using Json = nlohmann::ordered_json; // answers keep the chain's joint order

struct Query {
    Json id;                   // echoed back as given (string or whole number), null when absent
    Eigen::Isometry3d target;  // ^base T_tip
    Eigen::VectorXd seed;      // chain variables
};

// A query, or the reason it is malformed (naming the field).
using Parsed = std::variant<Query, std::string>;

// Parses one line; `id` is set as soon as it is read, so an error answer can carry it.
Parsed parseQuery(const std::string& line, const ChainModel& chain, Json& id);

} // namespace marionette::cli

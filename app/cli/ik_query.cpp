// Parsing one `ik` query line: JSON of bounded size and shape, then each field checked.

#include "ik_query.hpp"

#include <marionette/input.hpp>

#include <cmath>
#include <optional>

namespace marionette::cli {

namespace {

// A finite number within ±limit, or nothing.
std::optional<double> finiteNumber(const Json& value, double limit = 1e9)
{
    if (!value.is_number())
        return std::nullopt;
    const double number = value.get<double>();
    return std::isfinite(number) && std::abs(number) <= limit ? std::optional<double>(number) : std::nullopt;
}

// nlohmann's "[json.exception.parse_error.101] parse error at…" without the bracketed tag.
std::string withoutPrefix(const char* what)
{
    const std::string text = what;
    const auto end = text.find("] ");
    return text.front() == '[' && end != std::string::npos ? text.substr(end + 2) : text;
}

} // namespace

Parsed parseQuery(const std::string& line, const ChainModel& chain, Json& id)
{
    if (line.size() > limits::maxIkLineBytes)
        return "the line is " + std::to_string(line.size()) + " bytes, more than the limit of " + std::to_string(limits::maxIkLineBytes);
    // nesting, duplicate keys and numbers out of range, with the column and the JSON path
    if (const auto shape = checkJson(line, "")) {
        std::string where = shape->where;
        if (where.rfind("line 1, ", 0) == 0)
            where = where.substr(8);
        return where + ": " + shape->reason;
    }
    Json json;
    try {
        json = Json::parse(line);
    } catch (const Json::out_of_range& error) { // 1e999: JSON has no infinities, nlohmann refuses it
        return std::string("number out of range: ") + withoutPrefix(error.what());
    } catch (const Json::exception& error) {
        return std::string("not JSON: ") + withoutPrefix(error.what());
    }
    if (!json.is_object())
        return std::string("expected a JSON object");
    if (json.contains("id")) {
        // echoed back exactly: a string, or a whole number that 64 bits hold (2^64 + 1 would come back as another number)
        const Json& given = json["id"];
        if (!given.is_string() && !given.is_number_integer() && !given.is_null())
            return std::string("id: expected a string or a whole number from -2^63 to 2^64 - 1");
        id = given;
    }

    Query query;
    query.id = id;
    if (!json.contains("target") || !json["target"].is_object())
        return std::string("target: expected an object with position and orientation");
    const Json& target = json["target"];

    if (!target.contains("position") || !target["position"].is_array() || target["position"].size() != 3)
        return std::string("target.position: expected an array of 3 numbers (m)");
    Eigen::Vector3d position;
    for (int k = 0; k < 3; ++k) {
        const auto value = finiteNumber(target["position"][k], 1e6);
        if (!value)
            return "target.position[" + std::to_string(k) + "]: expected a finite number of metres, at most 1e6";
        position[k] = *value;
    }

    if (!target.contains("orientation") || !target["orientation"].is_object())
        return std::string("target.orientation: expected an object {x, y, z, w}");
    double coefficients[4];
    const char* names[4] = {"x", "y", "z", "w"};
    for (int k = 0; k < 4; ++k) {
        const Json& orientation = target["orientation"];
        const auto value = orientation.contains(names[k]) ? finiteNumber(orientation[names[k]]) : std::nullopt;
        if (!value)
            return std::string("target.orientation.") + names[k] + ": expected a finite number";
        coefficients[k] = *value;
    }
    Eigen::Quaterniond orientation(coefficients[3], coefficients[0], coefficients[1], coefficients[2]);
    // a quaternion far from unit length is a mistake, not rounding
    if (std::abs(orientation.norm() - 1.0) > 1e-2)
        return "target.orientation: quaternion of norm " + std::to_string(orientation.norm()) + ", expected a unit quaternion";
    orientation.normalize();
    query.target = Eigen::Isometry3d::Identity();
    query.target.linear() = orientation.toRotationMatrix();
    query.target.translation() = position;

    query.seed = chain.midConfiguration();
    if (json.contains("seed")) {
        if (!json["seed"].is_object())
            return std::string("seed: expected an object {\"joint_name\": value, ...}");
        for (const auto& [name, value] : json["seed"].items()) {
            const int variable = chain.findVariable(name);
            if (variable < 0)
                return "seed." + name + ": no such joint between the base and the tip";
            const auto number = finiteNumber(value);
            if (!number)
                return "seed." + name + ": expected a finite number (rad or m)";
            query.seed[variable] = *number; // the solver clamps it into the limits
        }
    }
    return query;
}

} // namespace marionette::cli

#pragma once
// The stack format's reading and writing helpers, shared by stack_json.cpp and the task kinds
// (engine/src/task_kinds/), which read and write their own members. Internal to the engine.

#include "marionette/model.hpp"
#include "marionette/result.hpp"
#include "marionette/stack_json.hpp"
#include "marionette/tasks.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <optional>
#include <string>

namespace marionette {

namespace stack_format {

inline nlohmann::json vector3(const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }
inline nlohmann::json quaternion(const Eigen::Quaterniond& q) { return nlohmann::json{{"x", q.x()}, {"y", q.y()}, {"z", q.z()}, {"w", q.w()}}; }

inline bool isIdentity(const Eigen::Matrix3d& m) { return m.isApprox(Eigen::Matrix3d::Identity(), 1e-15); }

inline nlohmann::json selectionToJson(const AxisSelection& selection)
{
    nlohmann::json out;
    const int count = selection.count();
    const char* names[] = {"x", "y", "z"};
    if (count == 3) {
        out["select"] = "all";
    } else if (count == 2) {
        out["select"] = "line";
        for (int i = 0; i < 3; ++i)
            if (!selection.axes[i])
                out["along"] = names[i];
    } else if (count == 1) {
        out["select"] = "axis";
        for (int i = 0; i < 3; ++i)
            if (selection.axes[i])
                out["axis"] = names[i];
    } else {
        out["select"] = "none";
    }
    if (!isIdentity(selection.frame))
        out["frame"] = quaternion(Eigen::Quaterniond(selection.frame));
    return out;
}

} // namespace stack_format

// Reading: every failure names the file, the JSON path and the reason.
class StackReader {
public:
    using json = nlohmann::json;

    StackReader(const Model& model, std::string file, std::string prefix) : m_model(model), m_file(std::move(file)), m_prefix(std::move(prefix)) {}

    const Model& model() const { return m_model; }

    Error error(const std::string& path, const std::string& reason) const
    {
        std::string where = m_prefix;
        if (!path.empty())
            where += (where.empty() || path.front() == '[') ? path : "." + path;
        return Error{m_file, where, reason};
    }

    std::optional<Error> number(const json& value, const std::string& path, double& out) const
    {
        if (!value.is_number())
            return error(path, "expected a number");
        out = value.get<double>();
        if (!std::isfinite(out))
            return error(path, "must be finite");
        return std::nullopt;
    }

    // `target.key`, required: "missing" when absent
    std::optional<Error> need(const json& target, const std::string& targetPath, const char* key) const
    {
        if (!target.contains(key))
            return error(targetPath + "." + key, "missing");
        return std::nullopt;
    }

    std::optional<Error> vector(const json& value, const std::string& path, Eigen::Vector3d& out) const
    {
        if (!value.is_array() || value.size() != 3)
            return error(path, "expected an array of 3 numbers");
        for (int i = 0; i < 3; ++i)
            if (auto e = number(value[i], path + "[" + std::to_string(i) + "]", out[i]))
                return e;
        return std::nullopt;
    }

    std::optional<Error> quat(const json& value, const std::string& path, Eigen::Quaterniond& out) const
    {
        if (!value.is_object())
            return error(path, "expected a quaternion {\"x\", \"y\", \"z\", \"w\"}");
        double c[4];
        const char* names[] = {"x", "y", "z", "w"};
        for (int i = 0; i < 4; ++i) {
            if (!value.contains(names[i]))
                return error(path, std::string("missing \"") + names[i] + "\"");
            if (auto e = number(value[names[i]], path + "." + names[i], c[i]))
                return e;
        }
        out = Eigen::Quaterniond(c[3], c[0], c[1], c[2]);
        if (out.norm() < 1e-9)
            return error(path, "quaternion has zero length");
        out.normalize();
        return std::nullopt;
    }

    std::optional<Error> link(const json& value, const std::string& path, int& out) const
    {
        if (!value.is_string())
            return error(path, "expected a link name");
        out = m_model.findLink(value.get<std::string>());
        if (out < 0)
            return error(path, "unknown link '" + value.get<std::string>() + "'");
        return std::nullopt;
    }

    std::optional<Error> dof(const json& value, const std::string& path, int& out) const
    {
        if (!value.is_string())
            return error(path, "expected a joint name");
        const std::string name = value.get<std::string>();
        out = m_model.findDof(name);
        if (out < 0)
            return error(path, m_model.findJoint(name) < 0 ? "unknown joint '" + name + "'" : "joint '" + name + "' is fixed or a mimic: not a degree of freedom");
        return std::nullopt;
    }

    // {"joint name": number, ...} into `out`, one value per degree of freedom, those left out at
    // `fill`: joint values, or weights (`weights`: positive)
    std::optional<Error> jointNumbers(const json& value, const std::string& path, bool weights, double fill, Eigen::VectorXd& out) const
    {
        if (!value.is_object())
            return error(path, weights ? "expected {\"joint name\": weight, ...}" : "expected {\"joint name\": value, ...}");
        out = Eigen::VectorXd::Constant(m_model.dofCount(), fill);
        for (auto it = value.begin(); it != value.end(); ++it) {
            const std::string at = path + "." + it.key();
            int d = -1;
            if (auto e = dof(json(it.key()), at, d))
                return e;
            if (auto e = number(it.value(), at, out[d]))
                return e;
            if (weights && out[d] <= 0.0)
                return error(at, "must be positive");
        }
        return std::nullopt;
    }

    std::optional<Error> boolean(const json& object, const char* key, const std::string& path, bool& out) const
    {
        if (!object.contains(key))
            return std::nullopt;
        if (!object[key].is_boolean())
            return error(path + "." + key, "expected true or false");
        out = object[key].get<bool>();
        return std::nullopt;
    }

    std::optional<Error> selection(const json& value, const std::string& path, AxisSelection& out) const
    {
        if (!value.is_object())
            return error(path, "expected an axis selection object");
        Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
        if (value.contains("frame")) {
            Eigen::Quaterniond q;
            if (auto e = quat(value["frame"], path + ".frame", q))
                return e;
            frame = q.toRotationMatrix();
        }
        auto axisIndex = [&](const char* key, int& index) -> std::optional<Error> {
            if (!value.contains(key) || !value[key].is_string())
                return error(path + "." + key, "expected \"x\", \"y\" or \"z\"");
            const std::string name = value[key].get<std::string>();
            index = name == "x" ? 0 : name == "y" ? 1 : name == "z" ? 2 : -1;
            if (index < 0)
                return error(path + "." + key, "expected \"x\", \"y\" or \"z\", got '" + name + "'");
            return std::nullopt;
        };
        if (value.contains("select") && !value["select"].is_string())
            return error(path + ".select", "expected \"all\", \"axis\", \"line\", \"plane\" or \"none\"");
        const std::string select = value.value("select", std::string("all"));
        int index = 0;
        if (select == "all") {
            out = AxisSelection::all(frame);
        } else if (select == "axis" || select == "plane") {
            if (auto e = axisIndex(select == "axis" ? "axis" : "normal", index))
                return e;
            out = AxisSelection::axis(index, frame);
        } else if (select == "line") {
            if (auto e = axisIndex("along", index))
                return e;
            out = AxisSelection::line(index, frame);
        } else if (select == "none") {
            out = AxisSelection{frame, {false, false, false}};
        } else {
            return error(path + ".select", "expected \"all\", \"axis\", \"line\", \"plane\" or \"none\", got '" + select + "'");
        }
        return std::nullopt;
    }

    std::optional<Error> task(const json& value, const std::string& path, Task& out) const;
    std::optional<Error> options(const json& value, const std::string& path, SolverOptions& out) const;
    std::optional<Error> selfCollision(const json& value, const std::string& path, SelfCollisionOptions& out) const;

private:
    const Model& m_model;
    std::string m_file;
    std::string m_prefix;
};

} // namespace marionette

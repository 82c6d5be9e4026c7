#include "arguments.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace marionette::cli {

ArgumentParser::ArgumentParser(std::string command, std::string usage)
    : m_command(std::move(command)), m_usage(std::move(usage))
{
}

void ArgumentParser::addOption(const std::string& name, const std::string& help, const std::string& valueName)
{
    m_specs[name] = Spec{help, valueName, true};
    m_order.push_back(name);
}

void ArgumentParser::addFlag(const std::string& name, const std::string& help)
{
    m_specs[name] = Spec{help, {}, false};
    m_order.push_back(name);
}

bool ArgumentParser::parse(const std::vector<std::string>& args)
{
    bool onlyPositionals = false;
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& arg = args[i];
        if (onlyPositionals || arg.size() < 2 || arg[0] != '-' || arg == "-") {
            m_positionals.push_back(arg);
            continue;
        }
        if (arg == "--") {
            onlyPositionals = true;
            continue;
        }
        if (arg == "--help" || arg == "-h") {
            m_help = true;
            continue;
        }
        std::string name = arg;
        std::optional<std::string> inlineValue;
        if (const auto eq = arg.find('='); eq != std::string::npos) {
            name = arg.substr(0, eq);
            inlineValue = arg.substr(eq + 1);
        }
        const auto spec = m_specs.find(name);
        if (spec == m_specs.end()) {
            m_error = "unknown option '" + name + "' (see '" + m_command + " --help')";
            return false;
        }
        if (!spec->second.takesValue) {
            if (inlineValue) {
                m_error = "option '" + name + "' takes no value";
                return false;
            }
            m_values[name].push_back({});
            continue;
        }
        if (inlineValue) {
            m_values[name].push_back(*inlineValue);
        } else if (i + 1 < args.size()) {
            m_values[name].push_back(args[++i]);
        } else {
            m_error = "option '" + name + "' needs a value (" + spec->second.valueName + ")";
            return false;
        }
    }
    return true;
}

std::optional<int> ArgumentParser::parseCommand(const std::vector<std::string>& args, std::size_t positionals, const std::string& expected)
{
    if (!parse(args)) {
        std::cerr << m_command << ": " << m_error << "\n";
        return 2;
    }
    if (m_help) {
        std::cout << helpText();
        return 0;
    }
    if (m_positionals.size() != positionals) {
        std::cerr << m_command << ": expected " << expected << ", got " << m_positionals.size() << " arguments\n" << helpText();
        return 2;
    }
    return std::nullopt;
}

std::string ArgumentParser::helpText() const
{
    std::ostringstream text;
    text << "usage: " << m_usage << "\n";
    if (!m_order.empty())
        text << "\noptions:\n";
    for (const auto& name : m_order) {
        const Spec& spec = m_specs.at(name);
        std::string left = "  " + name + (spec.takesValue ? " " + spec.valueName : "");
        if (left.size() < 28)
            left.resize(28, ' ');
        else
            left += "\n" + std::string(28, ' ');
        text << left << spec.help << "\n";
    }
    text << "  --help                    show this help and exit\n";
    return text.str();
}

bool ArgumentParser::has(const std::string& name) const
{
    return m_values.count(name) > 0;
}

std::optional<std::string> ArgumentParser::value(const std::string& name) const
{
    const auto it = m_values.find(name);
    if (it == m_values.end() || it->second.empty())
        return std::nullopt;
    return it->second.back();
}

std::vector<std::string> ArgumentParser::values(const std::string& name) const
{
    const auto it = m_values.find(name);
    return it == m_values.end() ? std::vector<std::string>{} : it->second;
}

std::optional<double> ArgumentParser::number(const std::string& name, double fallback)
{
    const auto text = value(name);
    if (!text)
        return fallback;
    errno = 0;
    char* end = nullptr;
    const double parsed = std::strtod(text->c_str(), &end);
    if (text->empty() || *end != '\0' || errno == ERANGE || !std::isfinite(parsed)) {
        m_error = "option '" + name + "': '" + *text + "' is not a finite number";
        return std::nullopt;
    }
    return parsed;
}

std::optional<long> ArgumentParser::integer(const std::string& name, long fallback)
{
    const auto text = value(name);
    if (!text)
        return fallback;
    errno = 0;
    char* end = nullptr;
    const long parsed = std::strtol(text->c_str(), &end, 10);
    if (text->empty() || *end != '\0' || errno == ERANGE) {
        m_error = "option '" + name + "': '" + *text + "' is not a whole number";
        return std::nullopt;
    }
    return parsed;
}

} // namespace marionette::cli

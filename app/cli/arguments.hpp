#pragma once
// A small command-line parser: declared options (with or without a value, possibly repeated)
// and positional arguments. Unknown options and missing values are errors, never guesses.

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace marionette::cli {

class ArgumentParser {
public:
    ArgumentParser(std::string command, std::string usage);

    // An option that takes a value (`--name VALUE` or `--name=VALUE`); may be repeated.
    void addOption(const std::string& name, const std::string& help, const std::string& valueName = "VALUE");
    // An option without a value.
    void addFlag(const std::string& name, const std::string& help);

    // Parses; on failure returns false and error() says why. --help sets helpRequested().
    bool parse(const std::vector<std::string>& args);
    // The first step of every command: parses, prints the help or the error, and checks that
    // there are `positionals` positional arguments (`expected` names them). Returns the exit
    // code when the command is done (0 after --help, 2 on bad arguments), nullopt to go on.
    std::optional<int> parseCommand(const std::vector<std::string>& args, std::size_t positionals, const std::string& expected);

    bool helpRequested() const { return m_help; }
    const std::string& error() const { return m_error; }
    std::string helpText() const;

    bool has(const std::string& name) const;
    std::optional<std::string> value(const std::string& name) const; // the last one given
    std::vector<std::string> values(const std::string& name) const;  // every one, in order
    const std::vector<std::string>& positionals() const { return m_positionals; }

    // Typed accessors: nullopt and error() set when the value does not parse.
    std::optional<double> number(const std::string& name, double fallback);
    std::optional<long> integer(const std::string& name, long fallback);

private:
    struct Spec {
        std::string help;
        std::string valueName;
        bool takesValue = false;
    };
    std::string m_command;
    std::string m_usage;
    std::map<std::string, Spec> m_specs;
    std::vector<std::string> m_order;
    std::map<std::string, std::vector<std::string>> m_values;
    std::vector<std::string> m_positionals;
    std::string m_error;
    bool m_help = false;
};

} // namespace marionette::cli

// marionette-cli: the command-line face of Marionette's engine.

#include "commands.hpp"
#include "guard.hpp"

#include <cstring>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace {

struct Command {
    const char* name;
    const char* summary;
    std::function<int(const marionette::cli::Arguments&)> run;
};

const std::vector<Command>& commands()
{
    using namespace marionette::cli;
    static const std::vector<Command> table = {
        {"info", "print a robot's links, joints, limits, mass and centre of mass", runInfo},
        {"solve", "solve a whole-body task stack and print the configuration and report", runSolve},
        {"bake", "sample a clip of a motion project into a trajectory file", runBake},
        {"check", "check that a motion project's clips are feasible for the robot", runCheck},
        {"ik", "batch pose inverse kinematics for one chain, JSON lines on stdin and stdout", runIk},
        {"setup", "classify a robot, find its feet, hands and head, print its default stack", runSetup},
        {"new", "write a motion project for a robot with its automatic setup", runNew},
        {"import", "make a motion project from a joint trajectory (CSV, ROS 2 YAML, JSON) or motion capture (BVH)", runImport},
        {"retarget", "carry a humanoid's motion project over to another humanoid", runRetarget},
#ifdef MARIONETTE_HAVE_RENDER
        {"render", "render a robot at a pose into PNG files, headless", runRenderProgram},
#endif
    };
    return table;
}

void printUsage(std::ostream& out)
{
    out << "usage: marionette-cli COMMAND [ARGS...]\n"
           "       marionette-cli COMMAND --help\n"
           "       marionette-cli --version\n\ncommands:\n";
    for (const Command& command : commands()) {
        std::string name = command.name;
        name.resize(10, ' ');
        out << "  " << name << command.summary << "\n";
    }
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2) {
        printUsage(std::cerr);
        return 2;
    }
    const std::string name = argv[1];
    if (name == "--help" || name == "-h" || name == "help") {
        printUsage(std::cout);
        return 0;
    }
    if (name == "--version") {
        std::cout << "marionette-cli " << MARIONETTE_VERSION << "\n";
        return 0;
    }
    for (const Command& command : commands()) {
        if (name == command.name) {
            const marionette::cli::Arguments args(argv + 2, argv + argc);
            return marionette::cli::guardedMain("marionette-cli " + name, args, [&] { return command.run(args); });
        }
    }
    std::cerr << "marionette-cli: unknown command '" << name << "'\n";
    printUsage(std::cerr);
    return 2;
}

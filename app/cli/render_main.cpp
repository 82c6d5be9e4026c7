// marionette-render: the `render` command of marionette-cli in a program of its own, so that
// the commands that draw nothing start without loading Qt, OSMesa or assimp. marionette-cli
// runs it in its place (see render_front.cpp); it takes the arguments after `render`.

#include "commands.hpp"
#include "guard.hpp"

int main(int argc, char** argv)
{
    const marionette::cli::Arguments args(argv + 1, argv + argc);
    return marionette::cli::guardedMain("marionette-cli render", args, [&] { return marionette::cli::runRender(args); });
}

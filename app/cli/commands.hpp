#pragma once
// The subcommands of marionette-cli. Each takes the arguments after its name and returns the
// process exit code: 0 success, 1 a negative verdict (e.g. an infeasible motion), 2 bad input.

#include <string>
#include <vector>

namespace marionette::cli {

using Arguments = std::vector<std::string>;

int runInfo(const Arguments& args);
int runSolve(const Arguments& args);
int runBake(const Arguments& args);
int runCheck(const Arguments& args);
int runIk(const Arguments& args);
int runRender(const Arguments& args); // in marionette-render only: it links the renderer

// marionette-cli's `render`: runs marionette-render in this process's place (exec).
int runRenderProgram(const Arguments& args);
// marionette-render beside this program or in the installation's libexec folder; empty when absent.
std::string renderProgramPath();
int runSetup(const Arguments& args);
int runNew(const Arguments& args);
int runImport(const Arguments& args);
int runRetarget(const Arguments& args);

} // namespace marionette::cli

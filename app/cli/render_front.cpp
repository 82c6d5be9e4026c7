// `marionette-cli render`: replaces this process by marionette-render, found beside
// marionette-cli (the build tree) or in the libexec folder of the installation.

#include "commands.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace marionette::cli {

namespace {

// The folder of the running executable, from the kernel's link (not argv[0], which may be a bare name).
fs::path ownFolder()
{
    std::error_code error;
    const fs::path self = fs::read_symlink("/proc/self/exe", error);
    return error ? fs::path() : self.parent_path();
}

} // namespace

std::string renderProgramPath()
{
    const fs::path folder = ownFolder();
    if (folder.empty())
        return {};
    for (const fs::path& candidate : {folder / "marionette-render", folder / MARIONETTE_RENDER_FROM_BIN / "marionette-render"}) {
        std::error_code error;
        if (fs::is_regular_file(candidate, error) && ::access(candidate.c_str(), X_OK) == 0)
            return candidate.lexically_normal().string();
    }
    return {};
}

int runRenderProgram(const Arguments& args)
{
    const std::string program = renderProgramPath();
    if (program.empty()) {
        std::cerr << "marionette-cli render: the renderer (marionette-render) is not installed beside marionette-cli\n";
        return 2;
    }
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>("marionette-render"));
    for (const std::string& arg : args)
        argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    std::cout.flush();
    ::execv(program.c_str(), argv.data());
    std::cerr << "marionette-cli render: cannot run " << program << ": " << std::strerror(errno) << "\n";
    return 2;
}

} // namespace marionette::cli

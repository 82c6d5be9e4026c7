// Running the user's xacro: found on PATH or under AMENT_PREFIX_PATH, output through files.

#include "marionette/xacro.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace fs = std::filesystem;

namespace marionette {

namespace {

std::vector<std::string> split(const char* list)
{
    std::vector<std::string> parts;
    if (!list)
        return parts;
    std::stringstream stream(list);
    std::string part;
    while (std::getline(stream, part, ':'))
        if (!part.empty())
            parts.push_back(part);
    return parts;
}

bool executable(const fs::path& path)
{
    std::error_code error;
    return fs::is_regular_file(path, error) && ::access(path.c_str(), X_OK) == 0;
}

std::string readAll(const fs::path& path)
{
    std::ifstream stream(path, std::ios::binary);
    std::stringstream buffer;
    buffer << stream.rdbuf();
    return buffer.str();
}

} // namespace

bool isXacroFile(std::string_view path)
{
    return path.size() >= 6 && path.substr(path.size() - 6) == ".xacro";
}

std::string findXacro()
{
    for (const std::string& folder : split(std::getenv("PATH")))
        if (executable(fs::path(folder) / "xacro"))
            return (fs::path(folder) / "xacro").string();
    for (const std::string& prefix : split(std::getenv("AMENT_PREFIX_PATH")))
        for (const fs::path& candidate : {fs::path(prefix) / "bin" / "xacro", fs::path(prefix) / "lib" / "xacro" / "xacro"})
            if (executable(candidate))
                return candidate.string();
    return {};
}

Result<std::string> expandXacro(const std::string& path, const std::vector<std::string>& packagePaths)
{
    const std::string xacro = findXacro();
    if (xacro.empty())
        return Error{path, "", "is a xacro file and no 'xacro' program was found on PATH or under AMENT_PREFIX_PATH: source your ROS "
                               "installation (source /opt/ros/DISTRO/setup.bash) or convert it by hand with 'xacro " +
                                   fs::path(path).filename().string() + " > " + fs::path(path).stem().string() + "' and open the result"};
    // package roots for $(find PKG): ROS_PACKAGE_PATH of the child
    std::vector<std::string> environment;
    std::string rosPackagePath;
    for (const std::string& root : packagePaths)
        rosPackagePath += (rosPackagePath.empty() ? "" : ":") + fs::absolute(root).string();
    for (char** entry = environ; *entry; ++entry) {
        const std::string variable = *entry;
        if (variable.rfind("ROS_PACKAGE_PATH=", 0) == 0) {
            const std::string old = variable.substr(17);
            if (!old.empty())
                rosPackagePath += (rosPackagePath.empty() ? "" : ":") + old;
            continue;
        }
        environment.push_back(variable);
    }
    if (!rosPackagePath.empty())
        environment.push_back("ROS_PACKAGE_PATH=" + rosPackagePath);
    std::vector<char*> envp;
    for (std::string& variable : environment)
        envp.push_back(variable.data());
    envp.push_back(nullptr);

    // stdout and stderr into temporary files: no pipe can fill up and block
    static std::atomic<int> counter{0};
    std::error_code error;
    const fs::path scratch = fs::temp_directory_path(error) / ("marionette-xacro-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::create_directories(scratch, error);
    const std::string out = (scratch / "out.urdf").string();
    const std::string err = (scratch / "err.txt").string();
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    std::string program = xacro;
    std::string input = path;
    char* argv[] = {program.data(), input.data(), nullptr};
    pid_t child = 0;
    const int spawned = posix_spawn(&child, xacro.c_str(), &actions, nullptr, argv, envp.data());
    posix_spawn_file_actions_destroy(&actions);
    if (spawned != 0) {
        fs::remove_all(scratch, error);
        return Error{path, "", "could not run " + xacro + ": " + std::strerror(spawned)};
    }
    int status = 0;
    while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    std::string urdf = readAll(out);
    std::string message = readAll(err);
    fs::remove_all(scratch, error);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
        while (!message.empty() && (message.back() == '\n' || message.back() == '\r'))
            message.pop_back();
        return Error{path, "", xacro + " failed" + (message.empty() ? std::string() : ": " + message)};
    }
    if (urdf.empty())
        return Error{path, "", xacro + " printed nothing"};
    return urdf;
}

} // namespace marionette

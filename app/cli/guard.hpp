#pragma once
// The last line of defence of each program's main: an exception that escaped every reader
// becomes exit status 2 with the program, its input files and the reason, never an abort.

#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>
#include <vector>

namespace marionette::cli {

inline constexpr int ExitBadInput = 2;

// The arguments that name existing files, for the guard's message.
inline std::string inputFilesOf(const std::vector<std::string>& args)
{
    std::string files;
    for (const std::string& arg : args) {
        std::error_code error;
        if (arg.empty() || arg[0] == '-' || !std::filesystem::exists(arg, error))
            continue;
        files += (files.empty() ? "" : ", ") + arg;
    }
    return files;
}

// Runs `body` and turns any escaped exception into a message on stderr and exit status 2.
template <typename Body>
int guardedMain(const std::string& program, const std::vector<std::string>& args, Body&& body)
{
    auto report = [&](const std::string& reason) {
        const std::string files = inputFilesOf(args);
        std::cerr << program << ": " << (files.empty() ? std::string() : files + ": ") << "unexpected error: " << reason << "\n";
        return ExitBadInput;
    };
    try {
        return body();
    } catch (const std::bad_alloc&) {
        return report("out of memory (the input asks for more than this machine has)");
    } catch (const std::exception& exception) {
        return report(exception.what());
    } catch (...) {
        return report("unknown exception");
    }
}

} // namespace marionette::cli

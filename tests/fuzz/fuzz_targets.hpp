#pragma once
// In-process fuzz targets: each feeds one input to one reader and checks that the reader
// answers with a value or an error value. An exception escaping the reader is a finding (the
// target rethrows it as FuzzFinding); a crash or a hang is one too, caught by the runner.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace marionette::fuzz {

struct FuzzFinding : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Target {
    const char* name;
    void (*run)(const std::uint8_t* data, std::size_t size);
    // the seed corpus: files and folders of the source tree (relative to it) with real inputs
    std::vector<std::string> seeds;
};

// urdf, project, stack, ik_line.
const std::vector<Target>& targets();
const Target* findTarget(const std::string& name);

// Where the targets find their fixed inputs (robots, the project's folder): the source tree.
void setSourceDir(const std::string& dir);

} // namespace marionette::fuzz

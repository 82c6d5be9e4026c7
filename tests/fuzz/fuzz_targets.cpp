// The fuzz targets: the URDF reader, the project reader, the stack reader and the `ik` line parser.

#include "fuzz_targets.hpp"

#include "ik_query.hpp"

#include <marionette/chain_ik.hpp>
#include <marionette/input.hpp>
#include <marionette/project.hpp>
#include <marionette/stack_json.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#include <memory>
#include <string_view>

namespace marionette::fuzz {

namespace {

std::string sourceDir = MARIONETTE_FUZZ_SOURCE_DIR;

std::string_view textOf(const std::uint8_t* data, std::size_t size) { return {reinterpret_cast<const char*>(data), size}; }

// Every target runs its reader inside this: a reader may return an error, never throw.
template <typename Body>
void expectNoThrow(const char* target, Body&& body)
{
    try {
        body();
    } catch (const std::exception& exception) {
        throw FuzzFinding(std::string(target) + ": the reader threw instead of returning an error: " + exception.what());
    }
}

const Model& kid()
{
    static const std::shared_ptr<const Model> model = [] {
        auto loaded = loadUrdfFile(sourceDir + "/robots/kid/kid.urdf");
        if (!loaded)
            throw std::runtime_error(loaded.error().message());
        return loaded->model;
    }();
    return *model;
}

const ChainModel& arm6Chain()
{
    static const ChainModel chain = [] {
        auto loaded = loadUrdfFile(sourceDir + "/robots/arm6/arm6.urdf");
        if (!loaded)
            throw std::runtime_error(loaded.error().message());
        auto extracted = extractChain(*loaded->model, "base_link", "tool0");
        if (!extracted)
            throw std::runtime_error(extracted.error().message());
        return std::move(extracted.value());
    }();
    return chain;
}

void fuzzUrdf(const std::uint8_t* data, std::size_t size)
{
    expectNoThrow("urdf", [&] { (void)loadUrdfString(textOf(data, size), "fuzz.urdf", sourceDir + "/robots/kid"); });
}

void fuzzProject(const std::uint8_t* data, std::size_t size)
{
    // in the samples' folder, so that a relative robot path finds the bundled robots
    expectNoThrow("project", [&] { (void)readProject(std::string(textOf(data, size)), sourceDir + "/resources/projects/fuzz.marionette"); });
}

void fuzzStack(const std::uint8_t* data, std::size_t size)
{
    const Model& model = kid();
    expectNoThrow("stack", [&] {
        const auto json = parseJson(textOf(data, size), "fuzz.json");
        if (json)
            (void)stackFromJson(model, json.value(), "fuzz.json");
    });
}

void fuzzIkLine(const std::uint8_t* data, std::size_t size)
{
    const ChainModel& chain = arm6Chain();
    expectNoThrow("ik_line", [&] {
        cli::Json id;
        (void)cli::parseQuery(std::string(textOf(data, size)), chain, id);
        (void)id.dump(-1, ' ', false, cli::Json::error_handler_t::strict); // the id is echoed: it must be printable JSON
    });
}

} // namespace

void setSourceDir(const std::string& dir) { sourceDir = dir; }

const std::vector<Target>& targets()
{
    static const std::vector<Target> all = {
        {"urdf", fuzzUrdf, {"robots", "tests/data/urdf", "tests/data/meshes", "tests/data/fuzz/urdf"}},
        {"project", fuzzProject, {"resources/projects", "tests/data/projects", "tests/data/fuzz/project"}},
        {"stack", fuzzStack, {"tests/data/stacks", "tests/data/fuzz/stack"}},
        {"ik_line", fuzzIkLine, {"tests/data/fuzz/ik_line"}},
    };
    return all;
}

const Target* findTarget(const std::string& name)
{
    for (const Target& target : targets())
        if (name == target.name)
            return &target;
    return nullptr;
}

} // namespace marionette::fuzz

// marionette-cli ik: batch pose inverse kinematics for one chain, JSON lines in, JSON lines out.

#include "arguments.hpp"
#include "commands.hpp"
#include "ik_query.hpp"

#include <marionette/chain_ik.hpp>
#include <marionette/input.hpp>
#include <marionette/urdf.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <condition_variable>
#include <deque>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <variant>
#include <vector>

namespace marionette::cli {

namespace {

Json errorAnswer(const Json& id, long lineNumber, const std::string& reason)
{
    Json answer;
    answer["id"] = id;
    answer["line"] = lineNumber;
    answer["success"] = false;
    answer["error"] = "line " + std::to_string(lineNumber) + ": " + reason;
    return answer;
}

// Solves one input line into one answer line; `solved` says whether the query succeeded.
std::string solveLine(const std::string& line, long lineNumber, ChainIkSolver& solver, const ChainIkOptions& options,
                      ChainIkResult& result, bool& solved)
{
    solved = false;
    Json id = nullptr;
    const Parsed parsed = parseQuery(line, solver.chain(), id);
    if (const auto* reason = std::get_if<std::string>(&parsed))
        return errorAnswer(id, lineNumber, escapeNonUtf8(*reason)).dump(-1, ' ', false, Json::error_handler_t::replace);
    const Query& query = std::get<Query>(parsed);

    solver.solve(query.target, query.seed, options, result);
    const ChainModel& chain = solver.chain();
    Json answer;
    answer["id"] = query.id;
    answer["success"] = result.success;
    Json joints = Json::object();
    for (int v = 0; v < chain.variableCount(); ++v)
        joints[chain.variableNames[v]] = result.joints[v];
    answer["joints"] = std::move(joints);
    answer["position_error"] = result.positionError;
    answer["rotation_error"] = result.rotationError;
    answer["iterations"] = result.iterations;
    answer["time_us"] = result.timeUs;
    solved = result.success;
    return answer.dump(-1, ' ', false, Json::error_handler_t::replace);
}

// solveLine, with anything it throws answered as that line's error: worker threads have no guard above them.
std::string answerLine(const std::string& line, long lineNumber, ChainIkSolver& solver, const ChainIkOptions& options,
                       ChainIkResult& result, bool& solved)
{
    try {
        return solveLine(line, lineNumber, solver, options, result, solved);
    } catch (const std::exception& exception) {
        solved = false;
        return errorAnswer(nullptr, lineNumber, escapeNonUtf8(std::string("unexpected error: ") + exception.what())).dump(-1, ' ', false,
                                                                                                                         Json::error_handler_t::replace);
    }
}

bool blank(const std::string& line)
{
    return line.find_first_not_of(" \t\r\n") == std::string::npos;
}

// Reads stdin on the calling thread, solves on `threads` workers, writes answers in input order
// from a writer thread as soon as the next one in order is ready. Returns whether all succeeded.
bool runPipeline(const ChainModel& chain, const ChainIkOptions& options, int threads)
{
    struct Job {
        long sequence;
        long lineNumber;
        std::string line;
    };
    std::mutex mutex;
    std::condition_variable jobReady, answerReady, spaceFree;
    std::deque<Job> jobs;
    std::map<long, std::string> answers; // by sequence, waiting for their turn
    long nextToWrite = 0;
    bool endOfInput = false;
    bool allSolved = true;
    const long window = 256L * threads; // queries in flight at most, so memory stays bounded

    std::vector<std::thread> workers;
    for (int t = 0; t < threads; ++t) {
        workers.emplace_back([&] {
            ChainIkSolver solver(chain);
            ChainIkResult result;
            for (;;) {
                Job job;
                {
                    std::unique_lock lock(mutex);
                    jobReady.wait(lock, [&] { return !jobs.empty() || endOfInput; });
                    if (jobs.empty())
                        return;
                    job = std::move(jobs.front());
                    jobs.pop_front();
                }
                bool solved = false;
                std::string answer = answerLine(job.line, job.lineNumber, solver, options, result, solved);
                {
                    std::lock_guard lock(mutex);
                    answers.emplace(job.sequence, std::move(answer));
                    allSolved = allSolved && solved;
                }
                answerReady.notify_all();
            }
        });
    }

    long sequence = 0;
    std::thread writer([&] {
        std::unique_lock lock(mutex);
        for (;;) {
            answerReady.wait(lock, [&] { return answers.count(nextToWrite) > 0 || (endOfInput && nextToWrite == sequence); });
            if (answers.count(nextToWrite) == 0)
                return;
            // write every answer that is next in order, then flush once
            while (answers.count(nextToWrite) > 0) {
                const std::string text = std::move(answers[nextToWrite]);
                answers.erase(nextToWrite++);
                lock.unlock();
                std::cout << text << '\n';
                lock.lock();
            }
            lock.unlock();
            std::cout.flush();
            spaceFree.notify_all();
            lock.lock();
        }
    });

    std::string line;
    long lineNumber = 0;
    while (std::getline(std::cin, line)) {
        ++lineNumber;
        if (blank(line))
            continue;
        std::unique_lock lock(mutex);
        spaceFree.wait(lock, [&] { return sequence - nextToWrite < window; });
        jobs.push_back({sequence++, lineNumber, std::move(line)});
        lock.unlock();
        jobReady.notify_one();
    }
    {
        std::lock_guard lock(mutex);
        endOfInput = true;
    }
    jobReady.notify_all();
    for (std::thread& worker : workers)
        worker.join();
    answerReady.notify_all();
    writer.join();
    return allSolved;
}

} // namespace

int runIk(const Arguments& args)
{
    std::ios::sync_with_stdio(false); // before any I/O: stdin and stdout carry bulk JSON lines
    std::cin.tie(nullptr);            // the reader thread must not flush cout under the writer
    ArgumentParser parser("marionette-cli ik",
                          "marionette-cli ik ROBOT.urdf --base LINK --tip LINK [--timeout-ms 5] [--tolerance 1e-5]\n"
                          "                  [--max-iterations N] [--threads N] [--package-path DIR]...\n\n"
                          "Pose inverse kinematics for the chain base → tip, one query per line of stdin:\n"
                          "  {\"id\": 7, \"target\": {\"position\": [x, y, z], \"orientation\": {\"x\": .., \"y\": .., \"z\": .., \"w\": ..}},\n"
                          "   \"seed\": {\"joint_name\": value, ...}}\n"
                          "position in metres and orientation (unit quaternion) of the tip in the base link's frame; seed\n"
                          "optional, per joint (rad or m), default the middle of each joint's range. One answer per query\n"
                          "on stdout, in input order:\n"
                          "  {\"id\": 7, \"success\": true, \"joints\": {...}, \"position_error\": m, \"rotation_error\": rad,\n"
                          "   \"iterations\": n, \"time_us\": t}\n"
                          "success: both errors below the tolerance, joints within their limits, within the timeout.\n"
                          "A malformed line gets {\"id\", \"line\", \"success\": false, \"error\"} and the rest goes on.\n"
                          "Exit code 0 when every query succeeded, 1 otherwise, 2 for bad arguments.");
    parser.addOption("--base", "the chain's base link; targets are expressed in its frame", "LINK");
    parser.addOption("--tip", "the chain's tip link", "LINK");
    parser.addOption("--timeout-ms", "time budget per query, random restarts included (default 5)", "MS");
    parser.addOption("--tolerance", "on the position error (m) and the rotation error (rad) (default 1e-5)", "TOL");
    parser.addOption("--max-iterations", "solver steps per query over all restarts (default 100000)", "N");
    parser.addOption("--threads", "queries solved in parallel; answers keep the input order (default 1)", "N");
    parser.addOption("--package-path", "a package root for package:// URIs (repeatable)", "DIR");
    const auto fail = [&](const std::string& message) {
        std::cerr << "marionette-cli ik: " << message << "\n";
        return 2;
    };
    if (const auto done = parser.parseCommand(args, 1, "one URDF file"))
        return *done;
    if (!parser.value("--base") || !parser.value("--tip"))
        return fail("--base LINK and --tip LINK are required");

    ChainIkOptions options;
    const auto timeout = parser.number("--timeout-ms", options.timeoutMs);
    const auto tolerance = parser.number("--tolerance", options.tolerance);
    const auto maxIterations = parser.integer("--max-iterations", options.maxIterations);
    const auto threads = parser.integer("--threads", 1);
    if (!timeout || !tolerance || !maxIterations || !threads)
        return fail(parser.error());
    if (!(*timeout > 0.0) || !std::isfinite(*timeout))
        return fail("--timeout-ms must be a positive number of milliseconds");
    if (!(*tolerance > 0.0) || !std::isfinite(*tolerance))
        return fail("--tolerance must be a positive number");
    if (*maxIterations < 1)
        return fail("--max-iterations must be at least 1");
    if (*threads < 1 || *threads > 256)
        return fail("--threads must be between 1 and 256");
    options.timeoutMs = *timeout;
    options.tolerance = *tolerance;
    options.maxIterations = *maxIterations;

    UrdfOptions urdfOptions;
    urdfOptions.packagePaths = parser.values("--package-path");
    const auto loaded = loadUrdfFile(parser.positionals().front(), urdfOptions);
    if (!loaded)
        return fail(loaded.error().message());
    // unresolved meshes do not matter for kinematics: no warnings on stderr
    const auto chain = extractChain(*loaded->model, *parser.value("--base"), *parser.value("--tip"));
    if (!chain)
        return fail(chain.error().message());

    return runPipeline(chain.value(), options, static_cast<int>(*threads)) ? 0 : 1;
}

} // namespace marionette::cli

// marionette-fuzz: a deterministic mutation fuzzer over the in-process targets, needing no
// special compiler. It replays the regression inputs (tests/data/fuzz/TARGET), then mutates the
// seed corpus with a fixed-seed generator for a number of runs or seconds. An escaped exception,
// a crash (SIGSEGV, SIGABRT, SIGBUS, SIGFPE) or a run longer than the hang limit writes the input
// to the crash folder and ends with status 1.
//
// usage: marionette-fuzz TARGET [--runs N] [--seconds S] [--seed K] [--hang-seconds H]
//                               [--crashes DIR] [--source DIR]

#include "fuzz_targets.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using marionette::fuzz::FuzzFinding;
using marionette::fuzz::Target;

namespace {

// The input being run and where a signal handler writes it: plain memory, async-signal-safe.
const std::uint8_t* currentData = nullptr;
std::size_t currentSize = 0;
char crashPath[4096];
char hangPath[4096];

void writeCurrent(const char* path)
{
    const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        return;
    std::size_t written = 0;
    while (written < currentSize) {
        const ssize_t n = ::write(fd, currentData + written, currentSize - written);
        if (n <= 0)
            break;
        written += std::size_t(n);
    }
    ::close(fd);
}

extern "C" void onCrash(int signal)
{
    writeCurrent(crashPath);
    const char message[] = "marionette-fuzz: crash (signal); the input is in the crash folder\n";
    (void)!::write(2, message, sizeof message - 1);
    ::signal(signal, SIG_DFL);
    ::raise(signal);
}

extern "C" void onHang(int)
{
    writeCurrent(hangPath);
    const char message[] = "marionette-fuzz: hang (over the hang limit); the input is in the crash folder\n";
    (void)!::write(2, message, sizeof message - 1);
    ::_exit(1);
}

// xorshift64*: the same mutations on every machine for a given seed.
struct Random {
    std::uint64_t state;
    std::uint64_t next()
    {
        state ^= state >> 12;
        state ^= state << 25;
        state ^= state >> 27;
        return state * 2685821657736338717ull;
    }
    std::size_t below(std::size_t n) { return n == 0 ? 0 : std::size_t(next() % n); }
};

using Bytes = std::vector<std::uint8_t>;

Bytes readBytes(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return Bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Files of a folder (recursively) or the file itself, in name order, up to 1 MiB each.
std::vector<Bytes> loadFiles(const fs::path& path)
{
    std::vector<fs::path> files;
    std::error_code error;
    if (fs::is_regular_file(path, error)) {
        files.push_back(path);
    } else if (fs::is_directory(path, error)) {
        for (const auto& entry : fs::recursive_directory_iterator(path, error))
            if (entry.is_regular_file() && entry.path().filename().string() != "README.md")
                files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    std::vector<Bytes> contents;
    for (const fs::path& file : files)
        if (fs::file_size(file, error) <= (1u << 20))
            contents.push_back(readBytes(file));
    return contents;
}

// Tokens that the readers' checks are about: limits, overflows, nesting, bad bytes.
const std::vector<std::string> dictionary = {
    "1e999", "-1e999", "1e-300", "4294967297", "18446744073709551617", "2147483648", "-1", "0", "NaN", "nan", "inf",
    "[[[[[[[[[[[[[[[[", "{\"a\":{\"a\":{\"a\":", "]]]]", "}}}}", "\"\"", "\\u0000", "\\ud800", "\xff", "\xc3\x28", "\xe9",
    "null", "true", "[]", "{}", ",", ":", "\"id\"", "\"clips\"", "\"tasks\"", "\"speed\"", "\"rate_hz\"", "\"frame_rate_hz\"",
    "\"max_iterations\"", "\"level\"", "\"joints\"", "<link name=\"x\"/>", "<joint", "</robot>", "type=\"revolute\"",
    "<mimic joint=\"", "xyz=\"", "1e308", "0.0", "\"duration_s\"", "\"keyframes\"", "\"target\"", "\"seed\"",
};

Bytes mutate(const Bytes& input, const std::vector<Bytes>& corpus, Random& random)
{
    Bytes data = input;
    const int steps = 1 + int(random.below(4));
    for (int s = 0; s < steps; ++s) {
        const std::size_t at = random.below(data.size() + 1);
        switch (random.below(8)) {
        case 0: // flip a bit
            if (!data.empty())
                data[random.below(data.size())] ^= std::uint8_t(1u << random.below(8));
            break;
        case 1: // set a byte
            if (!data.empty())
                data[random.below(data.size())] = std::uint8_t(random.next());
            break;
        case 2: { // erase a range
            const std::size_t length = std::min(data.size() - std::min(at, data.size()), 1 + random.below(64));
            data.erase(data.begin() + std::ptrdiff_t(at), data.begin() + std::ptrdiff_t(at + length));
            break;
        }
        case 3: { // insert a token
            const std::string& token = dictionary[random.below(dictionary.size())];
            data.insert(data.begin() + std::ptrdiff_t(at), token.begin(), token.end());
            break;
        }
        case 4: { // duplicate a range
            if (data.empty())
                break;
            const std::size_t from = random.below(data.size());
            const std::size_t length = std::min(data.size() - from, 1 + random.below(256));
            const Bytes chunk(data.begin() + std::ptrdiff_t(from), data.begin() + std::ptrdiff_t(from + length));
            data.insert(data.begin() + std::ptrdiff_t(std::min(at, data.size())), chunk.begin(), chunk.end());
            break;
        }
        case 5: { // splice in a range of another seed
            const Bytes& other = corpus[random.below(corpus.size())];
            if (other.empty())
                break;
            const std::size_t from = random.below(other.size());
            const std::size_t length = std::min(other.size() - from, 1 + random.below(512));
            data.insert(data.begin() + std::ptrdiff_t(at), other.begin() + std::ptrdiff_t(from), other.begin() + std::ptrdiff_t(from + length));
            break;
        }
        case 6: { // replace a digit run by an interesting number
            static const char* numbers[] = {"1e999", "4294967297", "1e-300", "-0", "9223372036854775808", "1e12", "0"};
            for (std::size_t i = at; i < data.size(); ++i) {
                if (data[i] >= '0' && data[i] <= '9') {
                    std::size_t end = i;
                    while (end < data.size() && ((data[end] >= '0' && data[end] <= '9') || data[end] == '.'))
                        ++end;
                    const std::string number = numbers[random.below(std::size(numbers))];
                    data.erase(data.begin() + std::ptrdiff_t(i), data.begin() + std::ptrdiff_t(end));
                    data.insert(data.begin() + std::ptrdiff_t(i), number.begin(), number.end());
                    break;
                }
            }
            break;
        }
        default: // truncate
            data.resize(at);
            break;
        }
    }
    if (data.size() > (4u << 20))
        data.resize(4u << 20);
    return data;
}

// Runs one input; false (after writing it) when the target reports a finding.
bool runOne(const Target& target, const Bytes& data, const fs::path& crashes, long run)
{
    currentData = data.data();
    currentSize = data.size();
    try {
        target.run(data.data(), data.size());
        return true;
    } catch (const FuzzFinding& finding) {
        const fs::path file = crashes / ("exception-" + std::string(target.name) + "-" + std::to_string(run));
        std::ofstream(file, std::ios::binary).write(reinterpret_cast<const char*>(data.data()), std::streamsize(data.size()));
        std::cerr << "marionette-fuzz: " << finding.what() << " (input written to " << file.string() << ")\n";
        return false;
    }
}

void armWatchdog(int seconds)
{
    itimerval timer{};
    timer.it_value.tv_sec = seconds;
    ::setitimer(ITIMER_REAL, &timer, nullptr);
}

} // namespace

int main(int argc, char** argv)
{
    if (argc < 2 || !marionette::fuzz::findTarget(argv[1])) {
        std::cerr << "usage: marionette-fuzz TARGET [--runs N] [--seconds S] [--seed K] [--hang-seconds H] [--crashes DIR] [--source DIR]\n"
                     "targets:";
        for (const Target& target : marionette::fuzz::targets())
            std::cerr << " " << target.name;
        std::cerr << "\n";
        return 2;
    }
    const Target& target = *marionette::fuzz::findTarget(argv[1]);
    long runs = -1;
    double seconds = -1.0;
    std::uint64_t seed = 1;
    int hangSeconds = 10;
    fs::path crashes = fs::current_path();
    fs::path source = MARIONETTE_FUZZ_SOURCE_DIR;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string option = argv[i];
        const char* value = argv[i + 1];
        if (option == "--runs")
            runs = std::atol(value);
        else if (option == "--seconds")
            seconds = std::atof(value);
        else if (option == "--seed")
            seed = std::strtoull(value, nullptr, 10);
        else if (option == "--hang-seconds")
            hangSeconds = std::max(1, std::atoi(value));
        else if (option == "--crashes")
            crashes = value;
        else if (option == "--source")
            source = value;
        else {
            std::cerr << "marionette-fuzz: unknown option '" << option << "'\n";
            return 2;
        }
    }
    if (runs < 0 && seconds < 0)
        runs = 1000;
    marionette::fuzz::setSourceDir(source.string());
    fs::create_directories(crashes);
    std::snprintf(crashPath, sizeof crashPath, "%s/crash-%s", crashes.c_str(), target.name);
    std::snprintf(hangPath, sizeof hangPath, "%s/hang-%s", crashes.c_str(), target.name);
    for (const int signal : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL})
        ::signal(signal, onCrash);
    ::signal(SIGALRM, onHang);

    // the seed corpus, and first the regression inputs of earlier findings, each run as it is
    std::vector<Bytes> corpus;
    for (const std::string& relative : target.seeds)
        for (Bytes& bytes : loadFiles(source / relative))
            corpus.push_back(std::move(bytes));
    if (corpus.empty())
        corpus.push_back({});
    long done = 0;
    for (const Bytes& input : corpus) {
        armWatchdog(hangSeconds);
        if (!runOne(target, input, crashes, done++))
            return 1;
    }

    Random random{seed * 0x9E3779B97F4A7C15ull + 1};
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    long mutated = 0;
    double lastReport = 0.0;
    while ((runs < 0 || mutated < runs) && (seconds < 0 || elapsed() < seconds)) {
        const Bytes input = mutate(corpus[random.below(corpus.size())], corpus, random);
        armWatchdog(hangSeconds);
        if (!runOne(target, input, crashes, done))
            return 1;
        ++done;
        ++mutated;
        if (elapsed() - lastReport >= 10.0) { // progress on stderr for long runs
            lastReport = elapsed();
            std::cerr << "marionette-fuzz " << target.name << ": " << mutated << " runs, " << long(elapsed()) << " s\n";
        }
    }
    armWatchdog(0);
    std::cout << "marionette-fuzz " << target.name << ": " << corpus.size() << " corpus inputs and " << mutated << " mutations in "
              << elapsed() << " s, no crash, no hang, no escaped exception\n";
    return 0;
}

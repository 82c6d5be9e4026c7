// Atomic saves through a temporary file, fsync and rename (POSIX).

#include "marionette/atomic_file.hpp"
#include "marionette/input.hpp"

#include <cerrno>
#include <csignal>
#include <mutex>
#include <pthread.h>
#include <signal.h>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <unistd.h>
#include <vector>

namespace marionette {

namespace {

std::string systemReason(const char* what)
{
    return std::string(what) + ": " + std::strerror(errno);
}

// The temporary files being written, so that a fatal signal can remove them before the process
// ends. Fixed slots of fixed size: the signal handler may only read memory and call unlink().
constexpr int maxTemporaries = 64;
constexpr std::size_t maxTemporaryPath = 4096;
char temporaries[maxTemporaries][maxTemporaryPath];
volatile std::sig_atomic_t temporaryInUse[maxTemporaries];
std::mutex temporaryMutex;
constexpr int cleanedSignals[] = {SIGTERM, SIGINT, SIGHUP, SIGXFSZ, SIGQUIT};

extern "C" void removeTemporariesAndDie(int signal)
{
    for (int i = 0; i < maxTemporaries; ++i)
        if (temporaryInUse[i])
            ::unlink(temporaries[i]);
    // then the signal's usual end (status, core dump) as if nothing had caught it
    ::signal(signal, SIG_DFL);
    ::raise(signal);
}

// Installs the handler for the signals that nothing else handles (the editor may have its own),
// and turns SIGXFSZ, which would kill the process mid-write, into a write error.
void installSignalCleanup()
{
    static std::once_flag once;
    std::call_once(once, [] {
        for (const int signal : cleanedSignals) {
            struct sigaction current {};
            if (::sigaction(signal, nullptr, &current) != 0 || current.sa_handler != SIG_DFL)
                continue;
            struct sigaction action {};
            // over the file size limit, write() then fails with EFBIG: reported, the temporary removed
            action.sa_handler = signal == SIGXFSZ ? SIG_IGN : removeTemporariesAndDie;
            sigemptyset(&action.sa_mask);
            ::sigaction(signal, &action, nullptr);
        }
    });
}

// A temporary file that a signal removes too; -1 when every slot is taken (the file is then
// cleaned on the ordinary paths only).
int registerTemporary(const std::string& path)
{
    installSignalCleanup();
    if (path.size() >= maxTemporaryPath)
        return -1;
    const std::lock_guard lock(temporaryMutex);
    for (int i = 0; i < maxTemporaries; ++i) {
        if (!temporaryInUse[i]) {
            std::memcpy(temporaries[i], path.c_str(), path.size() + 1);
            temporaryInUse[i] = 1;
            return i;
        }
    }
    return -1;
}

void unregisterTemporary(int slot)
{
    if (slot < 0)
        return;
    const std::lock_guard lock(temporaryMutex);
    temporaryInUse[slot] = 0;
}

// Blocks the signals that clean up while renames run, so that a set of files is replaced all
// together or not at all (SIGKILL and a power cut excepted).
class SignalBlock {
public:
    SignalBlock()
    {
        sigset_t set;
        sigemptyset(&set);
        for (const int signal : cleanedSignals)
            sigaddset(&set, signal);
        ::pthread_sigmask(SIG_BLOCK, &set, &m_previous);
    }
    ~SignalBlock() { ::pthread_sigmask(SIG_SETMASK, &m_previous, nullptr); }
    SignalBlock(const SignalBlock&) = delete;
    SignalBlock& operator=(const SignalBlock&) = delete;

private:
    sigset_t m_previous;
};

struct Temporary {
    std::string path;
    int slot = -1;
};

void discard(const Temporary& temporary)
{
    ::unlink(temporary.path.c_str());
    unregisterTemporary(temporary.slot);
}

// Writes `bytes` into a new temporary file beside `path`, flushed to disk and closed.
Result<Temporary> writeTemporary(const std::string& path, std::string_view bytes)
{
    const std::filesystem::path target(path);
    std::filesystem::path folder = target.parent_path();
    if (folder.empty())
        folder = ".";
    // the temporary file lives in the same folder so that rename() stays on one file system
    std::string pattern = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    Temporary temporary;
    int fd = -1;
    {
        // no signal between the file's creation and its registration
        const SignalBlock block;
        fd = ::mkstemp(name.data());
        if (fd < 0)
            return Error{path, "", systemReason("cannot create a temporary file next to it")};
        temporary.path = name.data();
        temporary.slot = registerTemporary(temporary.path);
    }
    auto fail = [&](const char* what) {
        const std::string reason = systemReason(what);
        if (fd >= 0)
            ::close(fd);
        discard(temporary);
        return Error{path, "", reason};
    };
    // write everything, retrying short writes
    std::size_t written = 0;
    while (written < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
        if (n < 0) {
            if (errno == EINTR)
                continue;
            return fail("cannot write the temporary file");
        }
        written += std::size_t(n);
    }
    // mkstemp creates 0600; a saved document gets the usual 0644 (less the umask)
    const mode_t mask = ::umask(0);
    ::umask(mask);
    ::fchmod(fd, 0666 & ~mask);
    if (::fsync(fd) != 0)
        return fail("cannot flush the temporary file to disk");
    const int closing = fd;
    fd = -1;
    if (::close(closing) != 0)
        return fail("cannot close the temporary file");
    return temporary;
}

void syncFolderOf(const std::string& path)
{
    std::filesystem::path folder = std::filesystem::path(path).parent_path();
    if (folder.empty())
        folder = ".";
    const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
}

} // namespace

std::optional<Error> writeFileAtomically(const std::string& path, std::string_view bytes)
{
    const FileContents file{path, bytes};
    return writeFilesAtomically(std::span<const FileContents>(&file, 1));
}

std::optional<Error> writeFilesAtomically(std::span<const FileContents> files)
{
    // every file to its temporary first: a failure there replaces nothing
    std::vector<Temporary> temporaries;
    for (const FileContents& file : files) {
        auto temporary = writeTemporary(file.path, file.bytes);
        if (!temporary) {
            for (const Temporary& written : temporaries)
                discard(written);
            return temporary.error();
        }
        temporaries.push_back(std::move(temporary.value()));
    }
    // then the renames, back to back with the cleaning signals held off
    std::optional<Error> failure;
    {
        const SignalBlock block;
        for (std::size_t i = 0; i < files.size(); ++i) {
            if (!failure && ::rename(temporaries[i].path.c_str(), files[i].path.c_str()) != 0) {
                failure = Error{files[i].path, "", systemReason("cannot replace the file")};
                if (i > 0)
                    failure->reason += " (the files before it in this save were replaced)";
            }
            if (failure)
                ::unlink(temporaries[i].path.c_str());
            unregisterTemporary(temporaries[i].slot);
        }
    }
    if (failure)
        return failure;
    // make the renames themselves durable
    for (const FileContents& file : files)
        syncFolderOf(file.path);
    return std::nullopt;
}

Result<std::string> readWholeFile(const std::string& path)
{
    return readInputFile(path); // regular files only, of bounded size
}

} // namespace marionette

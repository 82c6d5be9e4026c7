// Atomic saves through a temporary file, fsync and rename (POSIX).

#include "marionette/atomic_file.hpp"

#include <cerrno>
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

} // namespace

std::optional<Error> writeFileAtomically(const std::string& path, std::string_view bytes)
{
    const std::filesystem::path target(path);
    std::filesystem::path folder = target.parent_path();
    if (folder.empty())
        folder = ".";
    // the temporary file lives in the same folder so that rename() stays on one file system
    std::string pattern = (folder / ("." + target.filename().string() + ".tmp-XXXXXX")).string();
    std::vector<char> name(pattern.begin(), pattern.end());
    name.push_back('\0');
    const int fd = ::mkstemp(name.data());
    if (fd < 0)
        return Error{path, "", systemReason("cannot create a temporary file next to it")};
    const std::string temporary(name.data());
    auto fail = [&](const char* what) {
        const std::string reason = systemReason(what);
        ::close(fd);
        ::unlink(temporary.c_str());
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
    if (::close(fd) != 0) {
        const std::string reason = systemReason("cannot close the temporary file");
        ::unlink(temporary.c_str());
        return Error{path, "", reason};
    }
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const std::string reason = systemReason("cannot replace the file");
        ::unlink(temporary.c_str());
        return Error{path, "", reason};
    }
    // make the rename itself durable
    const int dir = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY);
    if (dir >= 0) {
        ::fsync(dir);
        ::close(dir);
    }
    return std::nullopt;
}

Result<std::string> readWholeFile(const std::string& path)
{
    std::error_code code;
    if (!std::filesystem::exists(path, code))
        return Error{path, "", "no such file"};
    if (std::filesystem::is_directory(path, code))
        return Error{path, "", "is a folder, not a file"};
    std::ifstream in(path, std::ios::binary);
    if (!in)
        return Error{path, "", "cannot open the file"};
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (in.bad())
        return Error{path, "", "cannot read the file"};
    return bytes;
}

} // namespace marionette

#include "fs/input_file.h"

#include "util/error.h"
#include "util/format.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace otm {

namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& label, const std::string& why)
{
    throw Error(label + ": " + path + ": " + why);
}

void check_stat(const struct stat& st, const std::string& path, const std::string& label, const std::string& kind,
                uint64_t max_bytes)
{
    if (S_ISDIR(st.st_mode))
        refuse(path, label, "is a directory; expected " + kind);
    if (S_ISFIFO(st.st_mode))
        refuse(path, label, "is a FIFO (named pipe), not a regular file; expected " + kind);
    if (S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode))
        refuse(path, label, "is a device, not a regular file; expected " + kind);
    if (!S_ISREG(st.st_mode))
        refuse(path, label, "is not a regular file (a socket?); expected " + kind);
    if (uint64_t(st.st_size) > max_bytes)
        refuse(path, label, "is " + std::to_string(uint64_t(st.st_size)) + " bytes, above the limit of "
                                + std::to_string(max_bytes) + " for " + kind);
}

}  // namespace

void check_input_file(const std::string& path, const std::string& label, const std::string& kind, uint64_t max_bytes)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT || errno == ENOTDIR)
            refuse(path, label, "no such file");
        refuse(path, label, "cannot read (" + std::string(std::strerror(errno)) + ")");
    }
    check_stat(st, path, label, kind, max_bytes);
}

std::string read_input_file(const std::string& path, const std::string& label, const std::string& kind,
                            uint64_t max_bytes)
{
    check_input_file(path, label, kind, max_bytes);
    const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0)
        refuse(path, label, "cannot read (" + std::string(std::strerror(errno)) + ")");
    std::string data;
    try {
        struct stat st {};
        if (::fstat(fd, &st) != 0)
            refuse(path, label, "cannot read (" + std::string(std::strerror(errno)) + ")");
        check_stat(st, path, label, kind, max_bytes);
        char buf[65536];
        for (;;) {
            const ssize_t n = ::read(fd, buf, sizeof buf);
            if (n < 0 && errno == EINTR)
                continue;
            if (n < 0)
                refuse(path, label, "cannot read (" + std::string(std::strerror(errno)) + ")");
            if (n == 0)
                break;
            if (data.size() + size_t(n) > max_bytes)
                refuse(path, label, "grew above the limit of " + std::to_string(max_bytes) + " bytes for " + kind
                                        + " while being read");
            data.append(buf, size_t(n));
        }
    } catch (...) {
        ::close(fd);
        throw;
    }
    ::close(fd);
    return data;
}

}  // namespace otm

#include "fs/output_file.h"

#include "util/error.h"

#include <atomic>
#include <cerrno>
#include <climits>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <random>
#include <set>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

namespace fs = std::filesystem;

namespace otm {

const char* const kTempPrefix = ".otm-tmp-";

namespace {

// ---- The signal handlers' registry: fixed slots, so the handler only reads and unlinks ----
constexpr int kSlots = 64;
constexpr size_t kPathMax = 4096;
struct Slot {
    std::atomic<int> state{ 0 };  // 0 free, 1 being filled, 2 live
    char path[kPathMax + 1];
};
Slot g_slots[kSlots];
struct sigaction g_previous[2];

extern "C" void remove_temps_and_die(int sig)
{
    for (Slot& s : g_slots)
        if (s.state.load(std::memory_order_acquire) == 2)
            ::unlink(s.path);  // async-signal-safe
    // The previous disposition (the default: terminate with this signal)
    struct sigaction& prev = g_previous[sig == SIGINT ? 0 : 1];
    ::sigaction(sig, &prev, nullptr);
    ::raise(sig);
}

void install_handlers()
{
    static std::once_flag once;
    std::call_once(once, [] {
        const int sigs[2] = { SIGINT, SIGTERM };
        for (int i = 0; i < 2; ++i) {
            struct sigaction cur {};
            ::sigaction(sigs[i], nullptr, &cur);
            if (cur.sa_handler != SIG_DFL)  // ignored, or the host's own: leave it
                continue;
            g_previous[i] = cur;
            struct sigaction sa {};
            sa.sa_handler = remove_temps_and_die;
            sigemptyset(&sa.sa_mask);
            sa.sa_flags = SA_RESETHAND;
            ::sigaction(sigs[i], &sa, nullptr);
        }
    });
}

int register_temp(const std::string& path)
{
    if (path.size() > kPathMax)
        return -1;
    install_handlers();
    for (int i = 0; i < kSlots; ++i) {
        int expected = 0;
        if (g_slots[i].state.compare_exchange_strong(expected, 1)) {
            std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
            g_slots[i].state.store(2, std::memory_order_release);
            return i;
        }
    }
    return -1;  // more than 64 live outputs: the destructor still removes it
}

void release_temp(int slot)
{
    if (slot >= 0)
        g_slots[slot].state.store(0, std::memory_order_release);
}

// Cuts a UTF-8 string to at most n bytes, not inside a character
std::string cut(const std::string& s, size_t n)
{
    if (s.size() <= n)
        return s;
    while (n > 0 && (static_cast<unsigned char>(s[n]) & 0xC0) == 0x80)
        --n;
    return s.substr(0, n);
}

// ".otm-tmp-<pid>-<n>-<random>-<name>", the name cut so that it all fits NAME_MAX, the
// extension kept where it is short
std::string temp_name(const std::string& filename)
{
    static std::atomic<unsigned> counter{ 0 };
    static const unsigned salt = std::random_device{}();
    char head[64];
    std::snprintf(head, sizeof head, "%s%ld-%u-%08x-", kTempPrefix, long(::getpid()), counter++,
                  salt ^ unsigned(std::time(nullptr)));
    const size_t limit = NAME_MAX;
    const std::string ext = fs::path(filename).extension().string();
    std::string stem = filename;
    std::string tail;
    if (!ext.empty() && ext.size() <= 16) {
        stem = filename.substr(0, filename.size() - ext.size());
        tail = ext;
    }
    const size_t room = limit - std::strlen(head) - tail.size();
    return std::string(head) + cut(stem, room) + tail;
}

std::string errno_text(int e) { return std::strerror(e); }

bool same_file(const fs::path& a, const fs::path& b)
{
    std::error_code ec;
    return fs::exists(a, ec) && fs::exists(b, ec) && fs::equivalent(a, b, ec) && !ec;
}

void clean_once(const std::string& dir)
{
    static std::mutex m;
    static std::set<std::string> done;
    std::lock_guard<std::mutex> lock(m);
    if (done.insert(dir).second)
        remove_stale_temp_files(dir);
}

}  // namespace

int remove_stale_temp_files(const std::string& dir)
{
    DIR* d = ::opendir(dir.c_str());
    if (!d)
        return 0;
    int removed = 0;
    const size_t plen = std::strlen(kTempPrefix);
    const std::time_t now = std::time(nullptr);
    while (const dirent* e = ::readdir(d)) {
        const char* n = e->d_name;
        if (std::strncmp(n, kTempPrefix, plen) != 0)
            continue;
        char* end = nullptr;
        const long pid = std::strtol(n + plen, &end, 10);
        if (pid <= 0 || end == n + plen || *end != '-' || pid == long(::getpid()))
            continue;
        if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH)  // running (or not ours to ask): keep it
            continue;
        const std::string p = dir + "/" + n;
        struct stat st {};
        if (::lstat(p.c_str(), &st) != 0 || !S_ISREG(st.st_mode) || st.st_uid != ::geteuid() || now - st.st_mtime < 60)
            continue;
        removed += ::unlink(p.c_str()) == 0;
    }
    ::closedir(d);
    return removed;
}

OutputFile::OutputFile(const std::string& target, const std::vector<std::string>& inputs, bool force,
                       const std::string& label)
    : target_(target), shown_(target), label_(label)
{
    std::error_code ec;
    fs::path out(target);
    if (target.empty())
        throw Error((label.empty() ? std::string("output") : label) + ": empty file name");
    // A symlink is written through: the file it points to is replaced, the link stays
    if (fs::is_symlink(out, ec)) {
        const fs::path r = fs::weakly_canonical(out, ec);
        if (!ec)
            out = r;
    }
    target_ = out.string();
    const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
    if (!fs::is_directory(dir, ec))
        throw Error(name() + ": output directory " + dir.string() + " does not exist");
    if (fs::is_directory(out, ec))
        throw Error(name() + ": output is a directory, expected a file name");
    // A device, FIFO or socket is never replaced by a rename (-o /dev/null as root would
    // replace the device node)
    if (fs::exists(out, ec) && !fs::is_regular_file(out, ec))
        throw Error(name() + ": is not a regular file (a device, FIFO or socket); expected a file name");
    if (out.filename().string().size() > NAME_MAX)
        throw Error(name() + ": file name is " + std::to_string(out.filename().string().size())
                    + " bytes long; expected at most " + std::to_string(NAME_MAX));
    for (const std::string& in : inputs) {
        if (in.empty() || !same_file(out, in))
            continue;
        if (label.empty() && force)
            continue;
        if (label.empty())
            throw Error(name() + ": output is the same file as the input; pass --force to overwrite it");
        throw Error(name() + ": is the input file " + in + "; choose another file name");
    }
    if (::access(dir.c_str(), W_OK | X_OK) != 0)
        throw Error(name() + ": cannot write in " + dir.string() + " (" + errno_text(errno) + ")");
    clean_once(dir.string());
    temp_ = (dir / temp_name(out.filename().string())).string();
    slot_ = register_temp(temp_);
}

OutputFile::~OutputFile()
{
    if (!committed_)
        discard();
}

std::string OutputFile::name() const { return label_.empty() ? shown_ : label_ + ": " + shown_; }

void OutputFile::write(const std::string& data)
{
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        throw Error(name() + ": cannot write (" + errno_text(errno) + ")");
    size_t done = 0;
    while (done < data.size()) {
        const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
        if (n < 0 && errno == EINTR)
            continue;
        if (n <= 0) {
            const int e = n < 0 ? errno : ENOSPC;
            ::close(fd);
            ::unlink(temp_.c_str());
            throw Error(name() + ": cannot write (" + errno_text(e) + ")");
        }
        done += size_t(n);
    }
    if (::close(fd) != 0) {
        const int e = errno;
        ::unlink(temp_.c_str());
        throw Error(name() + ": cannot write (" + errno_text(e) + ")");
    }
}

void OutputFile::prepare_commit()
{
    struct stat tmp {};
    if (::stat(temp_.c_str(), &tmp) != 0)
        throw Error(name() + ": cannot write (the temporary file " + temp_ + " is gone: " + errno_text(errno) + ")");
    struct stat st {};
    if (::stat(target_.c_str(), &st) == 0 && S_ISREG(st.st_mode)) {
        // Keep the replaced file's owner (where we may) and mode
        if (st.st_uid != tmp.st_uid || st.st_gid != tmp.st_gid)
            (void)!::chown(temp_.c_str(), st.st_uid, st.st_gid);
        ::chmod(temp_.c_str(), st.st_mode & 07777);
    }
}

void OutputFile::commit()
{
    if (committed_)
        return;
    prepare_commit();
    if (::rename(temp_.c_str(), target_.c_str()) != 0) {
        const int e = errno;
        discard();
        throw Error(name() + ": cannot move the finished file into place (" + errno_text(e) + ")");
    }
    committed_ = true;
    release_temp(slot_);
    slot_ = -1;
}

void OutputFile::discard()
{
    if (!temp_.empty())
        ::unlink(temp_.c_str());
    release_temp(slot_);
    slot_ = -1;
}

OutputFile& OutputTransaction::add(const std::string& target, const std::vector<std::string>& inputs, bool force,
                                   const std::string& label)
{
    auto f = std::make_unique<OutputFile>(target, inputs, force, label);
    for (const auto& g : files_) {
        std::error_code ec;
        const bool same = fs::weakly_canonical(g->target_, ec) == fs::weakly_canonical(f->target_, ec)
                          || same_file(g->target_, f->target_);
        if (same)
            throw Error(f->name() + ": is also the file of " + g->name() + "; choose another file name");
    }
    files_.push_back(std::move(f));
    return *files_.back();
}

void OutputTransaction::commit()
{
    for (auto& f : files_)
        f->prepare_commit();
    // Keep each existing target (a hard link) until all renames have succeeded
    std::vector<std::string> backups(files_.size());
    for (size_t i = 0; i < files_.size(); ++i) {
        const fs::path t(files_[i]->target_);
        const std::string b = (t.parent_path().empty() ? fs::path(".") : t.parent_path()).string() + "/"
                              + temp_name(t.filename().string());
        if (::link(files_[i]->target_.c_str(), b.c_str()) == 0)
            backups[i] = b;
    }
    for (size_t i = 0; i < files_.size(); ++i) {
        OutputFile& f = *files_[i];
        if (::rename(f.temp_.c_str(), f.target_.c_str()) == 0) {
            f.committed_ = true;
            release_temp(f.slot_);
            f.slot_ = -1;
            continue;
        }
        const int e = errno;
        for (size_t j = 0; j < i; ++j) {  // put the earlier targets back
            if (!backups[j].empty())
                ::rename(backups[j].c_str(), files_[j]->target_.c_str());
            else
                ::unlink(files_[j]->target_.c_str());
        }
        for (size_t j = i; j < files_.size(); ++j)
            if (!backups[j].empty())
                ::unlink(backups[j].c_str());
        for (auto& g : files_)
            g->discard();
        throw Error(f.name() + ": cannot move the finished file into place (" + errno_text(e) + ")");
    }
    for (const std::string& b : backups)
        if (!b.empty())
            ::unlink(b.c_str());
}

void write_file_guarded(const std::string& target, const std::string& data, const std::vector<std::string>& inputs,
                        const std::string& label)
{
    OutputFile f(target, inputs, false, label);
    f.write(data);
    f.commit();
}

}  // namespace otm

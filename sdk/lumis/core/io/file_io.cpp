#include <lumis/core/io/file_io.hpp>

#include <lumis/core/error.hpp>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <filesystem>

namespace lumis {
namespace {

std::string quoted(std::string_view what, const std::string& path)
{
    return std::string(what) + " '" + path + "'";
}

std::string systemReason(int err) { return std::strerror(err); }

const char* kindOf(mode_t mode)
{
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISFIFO(mode)) return "a FIFO";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

// A file descriptor closed on every path out.
class Fd {
public:
    explicit Fd(int fd) : fd_(fd) {}
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    ~Fd() { close(); }
    int get() const { return fd_; }
    int close()
    {
        const int r = fd_ >= 0 ? ::close(fd_) : 0;
        fd_ = -1;
        return r;
    }

private:
    int fd_;
};

void writeAll(int fd, std::string_view bytes, const std::string& path)
{
    const char* p = bytes.data();
    std::size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, p, left);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Error("cannot write '" + path + "': " + systemReason(errno));
        }
        p += n;
        left -= static_cast<std::size_t>(n);
    }
}

std::string folderOf(const std::string& path)
{
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    return parent.empty() ? std::string(".") : parent.string();
}

// A name beside `path` that no other writer (thread or process) picks at the same time.
std::string temporaryNameFor(const std::string& path)
{
    static std::atomic<unsigned> counter{0};
    const std::filesystem::path p(path);
    std::string name = ".";
    name.append(p.filename().string()).append(".tmp.").append(std::to_string(::getpid()));
    name.append(".").append(std::to_string(counter.fetch_add(1)));
    return (p.parent_path() / name).string();
}

void refuseNonRegularTarget(const std::string& path)
{
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw Error("cannot write '" + path + "': it is " + kindOf(st.st_mode) + ", not a regular file");
}

// Writes and syncs a temporary beside `path`; returns its name. Removes it on failure.
std::string writeTemporary(const std::string& path, std::string_view bytes)
{
    refuseNonRegularTarget(path);
    const std::string tmp = temporaryNameFor(path);
    Fd fd(::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644));
    if (fd.get() < 0)
        throw Error("cannot write '" + path + "': " + systemReason(errno));
    try {
        writeAll(fd.get(), bytes, path);
        if (::fsync(fd.get()) != 0)
            throw Error("cannot write '" + path + "': " + systemReason(errno));
        if (fd.close() != 0)
            throw Error("cannot write '" + path + "': " + systemReason(errno));
    } catch (...) {
        fd.close();
        ::unlink(tmp.c_str());
        throw;
    }
    return tmp;
}

void syncFolder(const std::string& path)
{
    Fd dir(::open(folderOf(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC));
    if (dir.get() >= 0)
        ::fsync(dir.get()); // best effort: the rename is already atomic
}

void renameInto(const std::string& tmp, const std::string& path)
{
    if (::rename(tmp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        ::unlink(tmp.c_str());
        throw Error("cannot write '" + path + "': " + systemReason(err));
    }
}

} // namespace

std::string lowerExtension(const std::string& path)
{
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return ext;
}

std::uintmax_t regularFileSize(const std::string& path, std::string_view what)
{
    if (path.empty())
        throw Error("cannot read " + std::string(what) + ": no file name given");
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0)
        throw Error("cannot read " + quoted(what, path) + ": " +
                    (errno == ENOENT ? std::string("no such file") : systemReason(errno)));
    if (!S_ISREG(st.st_mode))
        throw Error("cannot read " + quoted(what, path) + ": it is " + kindOf(st.st_mode) +
                    (S_ISDIR(st.st_mode) ? "" : ", not a regular file"));
    return static_cast<std::uintmax_t>(st.st_size);
}

std::string readFileBytes(const std::string& path, std::uintmax_t max_bytes, std::string_view what)
{
    const std::uintmax_t size = regularFileSize(path, what);
    if (size > max_bytes)
        throw Error("cannot read " + quoted(what, path) + ": " + std::to_string(size) + " bytes, more than the " +
                    std::to_string(max_bytes) + " allowed");
    Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
    if (fd.get() < 0)
        throw Error("cannot read " + quoted(what, path) + ": " + systemReason(errno));
    // Read at most one byte past the limit: the file may grow between stat and read.
    std::string bytes;
    bytes.resize(static_cast<std::size_t>(size));
    std::size_t got = 0;
    for (;;) {
        if (got == bytes.size()) {
            if (bytes.size() > max_bytes)
                throw Error("cannot read " + quoted(what, path) + ": it grew past the " + std::to_string(max_bytes) +
                            " bytes allowed while being read");
            bytes.resize(std::min<std::uintmax_t>(max_bytes + 1, bytes.size() + 65536));
        }
        const ssize_t n = ::read(fd.get(), bytes.data() + got, bytes.size() - got);
        if (n < 0) {
            if (errno == EINTR) continue;
            throw Error("cannot read " + quoted(what, path) + ": " + systemReason(errno));
        }
        if (n == 0) break;
        got += static_cast<std::size_t>(n);
    }
    bytes.resize(got);
    return bytes;
}

void writeFileAtomically(const std::string& path, std::string_view bytes)
{
    const std::string tmp = writeTemporary(path, bytes);
    renameInto(tmp, path);
    syncFolder(path);
}

void AtomicFileSet::add(std::string path, std::string bytes) { files_.emplace_back(std::move(path), std::move(bytes)); }

void AtomicFileSet::commit()
{
    std::vector<std::string> temporaries;
    try {
        for (const auto& [path, bytes] : files_)
            temporaries.push_back(writeTemporary(path, bytes));
    } catch (const Error& e) {
        for (const std::string& t : temporaries)
            ::unlink(t.c_str());
        throw Error(what_ + ": " + e.what() + " (the previous files are unchanged)");
    }
    // Every file is on disk: the renames only swap names.
    for (std::size_t i = 0; i < files_.size(); ++i) {
        try {
            renameInto(temporaries[i], files_[i].first);
        } catch (const Error& e) {
            for (std::size_t j = i + 1; j < temporaries.size(); ++j)
                ::unlink(temporaries[j].c_str());
            throw Error(what_ + ": " + e.what());
        }
    }
    if (!files_.empty())
        syncFolder(files_.front().first);
    files_.clear();
}

void checkWritableOutput(const std::string& path, std::span<const std::string_view> extensions, std::string_view what)
{
    if (path.empty())
        throw Error("cannot write " + std::string(what) + ": no file name given");
    if (!extensions.empty()) {
        const std::string ext = lowerExtension(path);
        if (std::find(extensions.begin(), extensions.end(), ext) == extensions.end()) {
            std::string known;
            for (std::string_view e : extensions)
                known += (known.empty() ? "" : ", ") + std::string(e);
            throw Error("cannot write " + quoted(what, path) + ": unknown extension '" + ext + "' (use " + known + ")");
        }
    }
    struct stat st {};
    if (::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
        throw Error("cannot write " + quoted(what, path) + ": it is " + kindOf(st.st_mode) +
                    (S_ISDIR(st.st_mode) ? "" : ", not a regular file"));
    const std::string folder = folderOf(path);
    struct stat dir {};
    if (::stat(folder.c_str(), &dir) != 0 || !S_ISDIR(dir.st_mode))
        throw Error("cannot write " + quoted(what, path) + ": the folder '" + folder + "' does not exist");
    if (::access(folder.c_str(), W_OK | X_OK) != 0)
        throw Error("cannot write " + quoted(what, path) + ": the folder '" + folder + "' is not writable");
}

bool sameFile(const std::string& a, const std::string& b)
{
    struct stat sa {}, sb {};
    if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
        return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
    std::error_code ea, eb;
    const auto ca = std::filesystem::weakly_canonical(a, ea);
    const auto cb = std::filesystem::weakly_canonical(b, eb);
    if (ea || eb)
        return std::filesystem::path(a).lexically_normal() == std::filesystem::path(b).lexically_normal();
    return ca == cb;
}

} // namespace lumis

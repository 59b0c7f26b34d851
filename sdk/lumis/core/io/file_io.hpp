#pragma once
// Reading and writing files safely: every reader refuses what is not a regular file (a folder, a
// device, a FIFO) and what is larger than it can use, and every writer replaces its target
// atomically, so a full disk or a killed process never leaves a truncated file behind
// (docs/reliability.md).
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace lumis {

// The extension of `path` in lower case, with its dot (".exr"), or "" when it has none.
std::string lowerExtension(const std::string& path);

// The size of the regular file at `path`. Throws lumis::Error, naming `what` and the path, when
// it is missing, a folder, a device, a FIFO or a socket.
std::uintmax_t regularFileSize(const std::string& path, std::string_view what);

// The whole regular file at `path` (as regularFileSize checks it), refused with an Error when it
// is larger than `max_bytes`.
std::string readFileBytes(const std::string& path, std::uintmax_t max_bytes, std::string_view what);

// Replaces `path` with `bytes` atomically: a temporary file beside it, fsync, rename, fsync of the
// folder. On any failure (no space, file-size limit, permissions) it throws an Error naming the
// path and the reason, and the old file is untouched. Refuses to replace a non-regular file.
void writeFileAtomically(const std::string& path, std::string_view bytes);

// Files that replace their old versions together (the six faces of a cube map): all are written
// and synced to temporaries first and renamed only when every one succeeded, so a failure while
// writing leaves the whole old set.
class AtomicFileSet {
public:
    explicit AtomicFileSet(std::string what) : what_(std::move(what)) {}
    void add(std::string path, std::string bytes);
    void commit(); // throws Error naming the file that failed; the temporaries are removed

private:
    std::string what_;
    std::vector<std::pair<std::string, std::string>> files_;
};

// Checks, before any work, that `path` can be written: its folder exists and is writable, it is
// not an existing folder or special file, and its extension (lower case, with the dot) is one of
// `extensions` (empty: any). Throws an Error naming `what` and the path.
void checkWritableOutput(const std::string& path, std::span<const std::string_view> extensions,
                         std::string_view what);

// True when `a` and `b` name the same file: the same inode, or (when either does not exist yet)
// the same weakly canonical path.
bool sameFile(const std::string& a, const std::string& b);

} // namespace lumis

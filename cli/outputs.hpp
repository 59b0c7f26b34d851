#pragma once
// What a command writes, checked before any work (docs/rendering.md, "Outputs"): no output may
// replace one of the command's inputs or another of its outputs. Such a clash is a command-line
// mistake and exits 2, like the other usage errors; an output that cannot be written at all (no
// folder, not writable, a device) is an Error naming the file and exits 1.
#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lumis::cli {

// A mistake in the arguments found after parsing them (main turns it into exit code 2).
class UsageError : public Error {
public:
    using Error::Error;
};

// checkWritableOutput, with a device or folder named as such before its extension is judged
// (`--out /dev/full` is "a character device", not "an unknown extension").
inline void checkOutputFile(const std::string& path, std::span<const std::string_view> extensions, std::string_view what)
{
    checkWritableOutput(path, {}, what);
    checkWritableOutput(path, extensions, what);
}

class OutputPlan {
public:
    // `role` says what the file is in messages: "the input scene", "the estimate JSON".
    void addInput(std::string path, std::string role)
    {
        if (!path.empty())
            inputs_.push_back({std::move(path), std::move(role)});
    }
    void addOutput(std::string path, std::string role) { outputs_.push_back({std::move(path), std::move(role)}); }

    // Throws UsageError naming both files when an output is an input or two outputs are one file.
    void checkCollisions() const
    {
        for (std::size_t o = 0; o < outputs_.size(); ++o) {
            for (const Named& in : inputs_)
                if (sameFile(outputs_[o].path, in.path))
                    throw UsageError(describe(outputs_[o]) + " would replace " + describe(in) + "; choose another output name");
            for (std::size_t p = 0; p < o; ++p)
                if (sameFile(outputs_[o].path, outputs_[p].path))
                    throw UsageError(describe(outputs_[o]) + " and " + describe(outputs_[p]) + " are the same file");
        }
    }

private:
    struct Named {
        std::string path, role;
    };
    static std::string describe(const Named& n) { return n.role + " '" + n.path + "'"; }

    std::vector<Named> inputs_, outputs_;
};

} // namespace lumis::cli

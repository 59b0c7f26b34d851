#pragma once
// What the lumis fuzz targets share. The loaders take paths, so each fuzz input is written to a
// file in a private scratch folder (one per process) with the extension its content calls for,
// then loaded from there. A loader may answer bad input only with lumis::Error: anything else
// (a crash, a sanitizer report, another exception, a hang, a memory blow-up) is a finding.
#include <lumis/core/error.hpp>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace lumis::fuzz {

// The process's scratch folder ($TMPDIR/lumis-fuzz-<pid>), created on first use, removed at exit.
const std::string& scratchFolder();

// Makes `name` in the scratch folder a symbolic link to `target` (assets that inputs refer to).
void linkIntoScratch(const std::string& name, const std::string& target);

// True when the input starts with `prefix`.
bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view prefix);

// The input as a file named input<extension> in the scratch folder, rewritten per input.
class InputFile {
public:
    InputFile(const std::uint8_t* data, std::size_t size, std::string_view extension);
    ~InputFile();
    InputFile(const InputFile&) = delete;
    InputFile& operator=(const InputFile&) = delete;
    const std::string& path() const { return path_; }

private:
    std::string path_;
};

// Runs `load` and lets only lumis::Error through (the documented answer to bad input): any other
// exception escapes to libFuzzer, which reports it as a finding.
template <class Load>
void expectOnlyLumisErrors(Load&& load)
{
    try {
        load();
    } catch (const lumis::Error&) {
    }
}

} // namespace lumis::fuzz


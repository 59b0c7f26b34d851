#include "fuzz_input.hpp"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <unistd.h>

namespace lumis::fuzz {

namespace {

void removeScratchFolder()
{
    std::error_code ignored;
    std::filesystem::remove_all(scratchFolder(), ignored);
}

} // namespace

const std::string& scratchFolder()
{
    static const std::string folder = [] {
        const char* tmp = std::getenv("TMPDIR");
        const std::filesystem::path base = (tmp != nullptr && *tmp != '\0') ? tmp : "/tmp";
        const std::filesystem::path dir = base / ("lumis-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(dir);
        return dir.string();
    }();
    static const bool cleanup_registered = (std::atexit(removeScratchFolder) == 0);
    (void)cleanup_registered;
    return folder;
}

void linkIntoScratch(const std::string& name, const std::string& target)
{
    const std::filesystem::path link = std::filesystem::path(scratchFolder()) / name;
    std::error_code ignored;
    std::filesystem::remove(link, ignored);
    std::filesystem::create_symlink(target, link);
}

bool startsWith(const std::uint8_t* data, std::size_t size, std::string_view prefix)
{
    if (size < prefix.size())
        return false;
    for (std::size_t i = 0; i < prefix.size(); ++i)
        if (data[i] != static_cast<std::uint8_t>(prefix[i]))
            return false;
    return true;
}

InputFile::InputFile(const std::uint8_t* data, std::size_t size, std::string_view extension)
    : path_(scratchFolder() + "/input" + std::string(extension))
{
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    if (!out)
        throw std::runtime_error("fuzz harness: cannot write " + path_); // the harness, not lumis
}

InputFile::~InputFile()
{
    std::remove(path_.c_str());
}

} // namespace lumis::fuzz

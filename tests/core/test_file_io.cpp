// Safe reads and atomic writes (lumis/core/io/file_io.hpp): special files refused, a full disk or a
// file-size limit never leaves a truncated file, a set of files is replaced as a whole.
#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include "support/error_text.hpp"
#include "support/file_size_limit.hpp"
#include "support/temp_dir.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <string>

namespace lumis {
namespace {

using test::errorOf;

void put(const std::string& path, const std::string& bytes) { std::ofstream(path, std::ios::binary) << bytes; }

std::size_t filesIn(const std::filesystem::path& dir)
{
    return static_cast<std::size_t>(std::distance(std::filesystem::directory_iterator(dir), {}));
}

TEST(FileIo, ReadsARegularFileWhole)
{
    test::TempDir dir;
    const std::string path = dir.file("a.bin");
    const std::string bytes("a\0b\nc", 5);
    put(path, bytes);
    EXPECT_EQ(readFileBytes(path, 5, "test file"), bytes);
    EXPECT_EQ(regularFileSize(path, "test file"), 5u);
}

TEST(FileIo, RefusesMissingFilesFoldersDevicesAndFifos)
{
    test::TempDir dir;
    EXPECT_NE(errorOf([&] { readFileBytes(dir.file("none"), 100, "scene"); }).find("no such file"), std::string::npos);
    EXPECT_NE(errorOf([&] { readFileBytes(dir.path().string(), 100, "scene"); }).find("is a directory"),
              std::string::npos);
    const std::string dev = errorOf([] { readFileBytes("/dev/zero", 100, "model"); });
    EXPECT_NE(dev.find("model '/dev/zero'"), std::string::npos) << dev;
    EXPECT_NE(dev.find("character device"), std::string::npos) << dev;
    const std::string fifo = dir.file("pipe");
    ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
    // A FIFO would block a reader forever: it is refused without being opened.
    EXPECT_NE(errorOf([&] { readFileBytes(fifo, 100, "x"); }).find("FIFO"), std::string::npos);
    EXPECT_NE(errorOf([&] { regularFileSize("", "x"); }).find("no file name"), std::string::npos);
}

TEST(FileIo, RefusesFilesOverTheLimitBeforeReading)
{
    test::TempDir dir;
    const std::string path = dir.file("big");
    put(path, std::string(1000, 'x'));
    const std::string e = errorOf([&] { readFileBytes(path, 999, "mesh"); });
    EXPECT_NE(e.find("1000 bytes, more than the 999 allowed"), std::string::npos) << e;
    EXPECT_EQ(readFileBytes(path, 1000, "mesh").size(), 1000u);
}

TEST(FileIo, AtomicWriteReplacesAndLeavesNoTemporary)
{
    test::TempDir dir;
    const std::string path = dir.file("out.json");
    put(path, "old");
    writeFileAtomically(path, "new contents");
    EXPECT_EQ(test::fileBytes(path), "new contents");
    EXPECT_EQ(filesIn(dir.path()), 1u);
    writeFileAtomically(dir.file("empty"), "");
    EXPECT_EQ(test::fileBytes(dir.file("empty")), "");
}

TEST(FileIo, AFailedWriteKeepsTheOldFileWholeAndNamesThePath)
{
    test::TempDir dir;
    const std::string path = dir.file("frame.png");
    const std::string old_bytes(3000, 'o');
    put(path, old_bytes);
    {
        // 1 MB into a 4 KB file-size limit: write() fails part-way with EFBIG.
        const test::FileSizeLimit limit(4096);
        EXPECT_THROW(writeFileAtomically(path, std::string(1 << 20, 'n')), Error);
    }
    EXPECT_EQ(test::fileBytes(path), old_bytes);
    EXPECT_EQ(filesIn(dir.path()), 1u) << "the temporary must be removed";
    const std::string e = errorOf([&] { writeFileAtomically(dir.file("no/such/folder/x.png"), "x"); });
    EXPECT_NE(e.find("no/such/folder/x.png"), std::string::npos) << e;
}

TEST(FileIo, RefusesToReplaceDevicesAndFolders)
{
    test::TempDir dir;
    EXPECT_NE(errorOf([] { writeFileAtomically("/dev/full", "x"); }).find("character device"), std::string::npos);
    EXPECT_NE(errorOf([&] { writeFileAtomically(dir.path().string(), "x"); }).find("directory"), std::string::npos);
    struct stat st {};
    ASSERT_EQ(::stat("/dev/full", &st), 0);
    EXPECT_TRUE(S_ISCHR(st.st_mode)) << "the device must still be there";
}

TEST(FileIo, AFileSetIsReplacedWholeOrNotAtAll)
{
    test::TempDir dir;
    const std::array<std::string, 3> names{"px.exr", "nx.exr", "py.exr"};
    for (const std::string& n : names)
        put(dir.file(n), "old " + n);
    // The third face does not fit under the limit: the first two must not be replaced either.
    {
        const test::FileSizeLimit limit(4096);
        AtomicFileSet set("cube map");
        set.add(dir.file(names[0]), "new 0");
        set.add(dir.file(names[1]), "new 1");
        set.add(dir.file(names[2]), std::string(1 << 20, 'n'));
        EXPECT_THROW(set.commit(), Error);
    }
    for (const std::string& n : names)
        EXPECT_EQ(test::fileBytes(dir.file(n)), "old " + n);
    EXPECT_EQ(filesIn(dir.path()), names.size());

    AtomicFileSet set("cube map");
    for (const std::string& n : names)
        set.add(dir.file(n), "new " + n);
    set.commit();
    for (const std::string& n : names)
        EXPECT_EQ(test::fileBytes(dir.file(n)), "new " + n);
}

TEST(FileIo, AFileSetErrorNamesTheSetAndTheFile)
{
    test::TempDir dir;
    AtomicFileSet set("cube map");
    set.add(dir.file("px.exr"), "a");
    set.add(dir.file("missing/nx.exr"), "b");
    const std::string e = errorOf([&] { set.commit(); });
    EXPECT_NE(e.find("cube map"), std::string::npos) << e;
    EXPECT_NE(e.find("missing/nx.exr"), std::string::npos) << e;
    EXPECT_FALSE(std::filesystem::exists(dir.file("px.exr")));
}

TEST(FileIo, OutputsAreCheckedBeforeTheWork)
{
    test::TempDir dir;
    constexpr std::array<std::string_view, 2> images{".png", ".exr"};
    EXPECT_NO_THROW(checkWritableOutput(dir.file("a.PNG"), images, "frame"));
    EXPECT_NE(errorOf([&] { checkWritableOutput(dir.file("a.jpg"), images, "frame"); })
                  .find("unknown extension '.jpg' (use .png, .exr)"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { checkWritableOutput(dir.file("none/a.png"), images, "frame"); }).find("does not exist"),
              std::string::npos);
    EXPECT_NE(errorOf([] { checkWritableOutput("/dev/full", {}, "frame"); }).find("character device"),
              std::string::npos);
    EXPECT_NE(errorOf([&] { checkWritableOutput(dir.path().string(), {}, "frame"); }).find("directory"),
              std::string::npos);
    EXPECT_NE(errorOf([] { checkWritableOutput("", {}, "frame"); }).find("no file name"), std::string::npos);
    if (::geteuid() != 0) { // root writes anywhere
        const std::filesystem::path ro = dir / "ro";
        std::filesystem::create_directory(ro);
        std::filesystem::permissions(ro, std::filesystem::perms::owner_read | std::filesystem::perms::owner_exec);
        EXPECT_NE(errorOf([&] { checkWritableOutput((ro / "a.png").string(), images, "frame"); }).find("not writable"),
                  std::string::npos);
        std::filesystem::permissions(ro, std::filesystem::perms::owner_all);
    }
}

TEST(FileIo, SameFileSeesThroughSpellingsAndLinks)
{
    test::TempDir dir;
    const std::string a = dir.file("scene.json");
    put(a, "{}");
    EXPECT_TRUE(sameFile(a, (dir.path() / "." / "scene.json").string()));
    std::filesystem::create_symlink(a, dir.file("link.json"));
    EXPECT_TRUE(sameFile(a, dir.file("link.json")));
    EXPECT_FALSE(sameFile(a, dir.file("scene.png")));
    EXPECT_TRUE(sameFile(dir.file("new.json"), (dir.path() / "sub" / ".." / "new.json").string()));
}

} // namespace
} // namespace lumis

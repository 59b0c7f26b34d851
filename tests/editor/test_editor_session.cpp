#include "editor_test_support.hpp"

#include <editor/core/editor_session.hpp>

#include <lumis/scene/document/document_file.hpp>
#include <support/file_size_limit.hpp>

#include <fstream>
#include <thread>

using namespace lumis;
using namespace lumis::editor;
namespace fs = std::filesystem;
using std::chrono::seconds;

namespace {

SessionOptions optionsIn(const test::ScratchFolder& scratch)
{
    SessionOptions o;
    o.default_materials = test::materialsFolder();
    o.recovery_folder = scratch.file("recovery");
    return o;
}

NodeId addNamed(EditorSession& session, const std::string& name)
{
    Node n;
    n.name = name;
    auto add = std::make_unique<AddNode>(std::move(n));
    AddNode* raw = add.get();
    session.commands().execute(std::move(add));
    return raw->id();
}

void copyModel(const fs::path& to)
{
    fs::create_directories(to.parent_path());
    fs::copy_file(test::sourcePath("data/models/sphere.glb"), to, fs::copy_options::overwrite_existing);
}

// Side-file times must differ from the scene's at the file system's resolution.
void tick() { std::this_thread::sleep_for(std::chrono::milliseconds(20)); }

} // namespace

TEST(EditorSession, NewSceneIsUntitledAndCleanUntilAnEdit)
{
    test::ScratchFolder scratch;
    EditorSession session(optionsIn(scratch));
    EXPECT_EQ(session.title(), "untitled");
    EXPECT_FALSE(session.modified());
    EXPECT_FALSE(session.needsSaveConfirmation());
    EXPECT_EQ(session.document().nodeCount(), 0u);
    EXPECT_FALSE(session.document().materials().empty()); // a new scene can take materials
    addNamed(session, "ball");
    EXPECT_TRUE(session.modified());
    EXPECT_TRUE(session.needsSaveConfirmation());
    EXPECT_EQ(session.title(), "untitled \xE2\x80\xA2");
    session.commands().undo();
    EXPECT_FALSE(session.modified()); // back at the clean point
    session.commands().redo();
    EXPECT_THROW(session.save(), Error); // no file yet
    EXPECT_NE(session.lastError().find("Save As"), std::string::npos);
}

TEST(EditorSession, SaveAsSaveAndOpen)
{
    test::ScratchFolder scratch;
    EditorSession session(optionsIn(scratch));
    const NodeId ball = addNamed(session, "ball");
    const std::string room = scratch.file("room.json");
    const auto generation = session.generation();
    session.saveAs(room);
    EXPECT_EQ(session.path(), room);
    EXPECT_EQ(session.title(), "room.json");
    EXPECT_FALSE(session.modified());
    EXPECT_EQ(session.generation(), generation); // no assets to rebase: same document, history kept
    EXPECT_TRUE(session.commands().canUndo());
    ASSERT_NE(loadSceneDocument(room, test::materialsFolder()).findByName("ball"), nullptr);

    session.commands().execute(std::make_unique<Rename>(ball, "big ball"));
    EXPECT_EQ(session.title(), "room.json \xE2\x80\xA2");
    session.save();
    EXPECT_FALSE(session.modified());
    EXPECT_NE(loadSceneDocument(room, test::materialsFolder()).findByName("big ball"), nullptr);

    EditorSession other(optionsIn(scratch));
    other.open(room);
    EXPECT_EQ(other.path(), room);
    EXPECT_FALSE(other.modified());
    EXPECT_FALSE(other.commands().canUndo());
    ASSERT_NE(other.document().findByName("big ball"), nullptr);
}

TEST(EditorSession, OpenFailureKeepsTheCurrentScene)
{
    test::ScratchFolder scratch;
    EditorSession session(optionsIn(scratch));
    addNamed(session, "keep me");
    const auto generation = session.generation();
    std::ofstream(scratch.file("broken.json")) << "{ not json";
    EXPECT_THROW(session.open(scratch.file("broken.json")), Error);
    EXPECT_NE(session.lastError().find("broken.json"), std::string::npos) << session.lastError();
    EXPECT_EQ(session.generation(), generation);
    EXPECT_NE(session.document().findByName("keep me"), nullptr);
    EXPECT_TRUE(session.modified());
}

TEST(EditorSession, AFailingSaveKeepsTheOldFileAndTheModifiedMarker)
{
    test::ScratchFolder scratch;
    EditorSession session(optionsIn(scratch));
    const NodeId ball = addNamed(session, "ball");
    const std::string room = scratch.file("room.json");
    session.saveAs(room);
    const std::string before = test::fileBytes(room);
    // A much longer file than the old one, on a "full disk".
    session.commands().execute(std::make_unique<Rename>(ball, std::string(3000, 'x')));
    {
        const test::FileSizeLimit full(before.size() + 100);
        EXPECT_THROW(session.save(), Error);
    }
    EXPECT_EQ(test::fileBytes(room), before);
    EXPECT_TRUE(session.modified());
    EXPECT_NE(session.lastError().find("not saved"), std::string::npos);
    EXPECT_NE(session.lastError().find("stays modified"), std::string::npos);
    // Save As onto a folder is refused the same way.
    fs::create_directories(scratch.file("a_folder.json"));
    EXPECT_THROW(session.saveAs(scratch.file("a_folder.json")), Error);
    EXPECT_EQ(session.path(), room);
    EXPECT_TRUE(session.modified());
    session.save(); // the disk has room again
    EXPECT_FALSE(session.modified());
}

TEST(EditorSession, SaveAsIntoAnotherFolderRebasesAssetPaths)
{
    test::ScratchFolder scratch;
    copyModel(scratch.path() / "a" / "models" / "ball.glb");
    const std::string first = scratch.file("a/room.json");
    {
        EditorSession seed(optionsIn(scratch));
        seed.saveAs(first);
    }
    EditorSession session(optionsIn(scratch));
    session.open(first);
    Node n;
    n.name = "ball";
    n.model = ModelComponent{"models/ball.glb"};
    session.commands().execute(std::make_unique<AddNode>(std::move(n)));
    const auto generation = session.generation();
    fs::create_directories(scratch.path() / "b");
    const std::string second = scratch.file("b/room.json");
    session.saveAs(second);
    EXPECT_EQ(session.path(), second);
    EXPECT_FALSE(session.modified());
    EXPECT_NE(session.generation(), generation); // reopened from the written file
    const Node* ball = session.document().findByName("ball");
    ASSERT_NE(ball, nullptr);
    EXPECT_EQ(ball->model->path, "../a/models/ball.glb");
    EXPECT_TRUE(fs::exists(session.document().resolvePath(ball->model->path)));
}

TEST(EditorSession, AutosavesEveryIntervalWhileModified)
{
    test::ScratchFolder scratch;
    SessionOptions options = optionsIn(scratch);
    options.autosave_interval = seconds(60);
    EditorSession session(options);
    const std::string room = scratch.file("room.json");
    session.saveAs(room);
    EXPECT_EQ(session.autosavePath(), scratch.file("room.autosave.json"));
    const SessionClock::time_point t0{};
    EXPECT_FALSE(session.autosaveIfDue(t0));           // clean: nothing to save
    EXPECT_FALSE(session.autosaveIfDue(t0 + seconds(120)));
    addNamed(session, "ball");
    EXPECT_FALSE(session.autosaveIfDue(t0 + seconds(150))); // 30 s since last seen clean
    EXPECT_FALSE(fs::exists(session.autosavePath()));
    EXPECT_TRUE(session.autosaveIfDue(t0 + seconds(180)));
    ASSERT_TRUE(fs::exists(session.autosavePath()));
    EXPECT_NE(loadSceneDocument(session.autosavePath(), test::materialsFolder()).findByName("ball"), nullptr);
    EXPECT_EQ(loadSceneDocument(room, test::materialsFolder()).nodeCount(), 0u); // the scene itself is untouched
    EXPECT_FALSE(session.autosaveIfDue(t0 + seconds(200)));
    EXPECT_TRUE(session.autosaveIfDue(t0 + seconds(240)));
    session.save(); // a clean save removes the side file
    EXPECT_FALSE(fs::exists(scratch.file("room.autosave.json")));
    EXPECT_FALSE(session.autosaveIfDue(t0 + seconds(400)));
}

TEST(EditorSession, AutosaveOffAndAutosaveFailureAreReported)
{
    test::ScratchFolder scratch;
    SessionOptions options = optionsIn(scratch);
    options.autosave_interval = seconds(0);
    EditorSession off(options);
    off.saveAs(scratch.file("off.json"));
    addNamed(off, "x");
    const SessionClock::time_point t0{};
    EXPECT_FALSE(off.autosaveIfDue(t0));
    EXPECT_FALSE(off.autosaveIfDue(t0 + seconds(1000)));
    EXPECT_FALSE(fs::exists(off.autosavePath()));

    options.autosave_interval = seconds(60);
    EditorSession session(options);
    session.saveAs(scratch.file("room.json"));
    addNamed(session, "x");
    fs::create_directories(session.autosavePath()); // the side file's name is taken by a folder
    EXPECT_FALSE(session.autosaveIfDue(t0));
    EXPECT_FALSE(session.autosaveIfDue(t0 + seconds(61)));
    EXPECT_NE(session.lastError().find("autosave failed"), std::string::npos) << session.lastError();
    EXPECT_TRUE(session.modified());
}

TEST(EditorSession, UntitledScenesAutosaveIntoTheRecoveryFolder)
{
    test::ScratchFolder scratch;
    copyModel(scratch.path() / "assets" / "ball.glb");
    EditorSession session(optionsIn(scratch));
    Node n;
    n.name = "ball";
    // A scene never saved has no folder: its assets may be anywhere.
    n.model = ModelComponent{fs::absolute(scratch.path() / "assets" / "ball.glb").string()};
    session.commands().execute(std::make_unique<AddNode>(std::move(n)));
    const std::string side = session.autosavePath();
    EXPECT_EQ(fs::path(side).parent_path(), fs::path(scratch.file("recovery")));
    session.autosaveNow();
    ASSERT_TRUE(fs::exists(side));

    // The next start finds it, and recovers it as a modified untitled scene.
    EditorSession next(optionsIn(scratch));
    const auto found = next.untitledRecoveryCandidates();
    ASSERT_EQ(found.size(), 1u);
    EXPECT_EQ(found[0].autosave_path, side);
    EXPECT_TRUE(found[0].scene_path.empty());
    next.recover(found[0]);
    EXPECT_TRUE(next.modified());
    EXPECT_EQ(next.title(), "untitled \xE2\x80\xA2");
    const Node* ball = next.document().findByName("ball");
    ASSERT_NE(ball, nullptr);
    EXPECT_TRUE(fs::exists(next.document().resolvePath(ball->model->path))); // rebased into the recovery folder
    // Saving it somewhere removes the side file.
    next.saveAs(scratch.file("saved.json"));
    EXPECT_FALSE(fs::exists(side));
    EXPECT_TRUE(fs::exists(next.document().resolvePath(next.document().findByName("ball")->model->path)));
}

TEST(EditorSession, RecoversASideFileNewerThanItsScene)
{
    test::ScratchFolder scratch;
    const std::string room = scratch.file("room.json");
    {
        EditorSession crashed(optionsIn(scratch));
        crashed.saveAs(room);
        tick();
        addNamed(crashed, "unsaved ball");
        crashed.autosaveNow();
        // ... and the process dies: no closeCleanly.
    }
    EditorSession session(optionsIn(scratch));
    const auto candidate = session.recoveryCandidate(room);
    ASSERT_TRUE(candidate);
    EXPECT_EQ(candidate->autosave_path, scratch.file("room.autosave.json"));
    EXPECT_EQ(candidate->scene_path, room);
    EXPECT_GT(candidate->autosave_time, candidate->scene_time);
    session.recover(*candidate);
    EXPECT_EQ(session.path(), room);
    EXPECT_TRUE(session.modified());
    EXPECT_FALSE(session.commands().canUndo());
    EXPECT_NE(session.document().findByName("unsaved ball"), nullptr);
    EXPECT_EQ(session.document().file(), room); // bound to the scene, not the side file
    EXPECT_TRUE(fs::exists(candidate->autosave_path)); // kept until the user saves
    session.save();
    EXPECT_FALSE(fs::exists(candidate->autosave_path));
    EXPECT_NE(loadSceneDocument(room, test::materialsFolder()).findByName("unsaved ball"), nullptr);
    EXPECT_FALSE(session.recoveryCandidate(room));
}

TEST(EditorSession, StaleOrDiscardedSideFilesAreNotOffered)
{
    test::ScratchFolder scratch;
    const std::string room = scratch.file("room.json");
    EditorSession session(optionsIn(scratch));
    session.saveAs(room);
    EXPECT_FALSE(session.recoveryCandidate(room)); // none
    addNamed(session, "x");
    session.autosaveNow();
    tick();
    // The scene was saved after the side file was written (by another program, say).
    fs::last_write_time(room, fs::last_write_time(session.autosavePath()) + seconds(5));
    EXPECT_FALSE(session.recoveryCandidate(room));
    fs::last_write_time(room, fs::last_write_time(session.autosavePath()) - seconds(5));
    const auto candidate = session.recoveryCandidate(room);
    ASSERT_TRUE(candidate);
    EditorSession::discardRecovery(*candidate);
    EXPECT_FALSE(fs::exists(candidate->autosave_path));
    EXPECT_FALSE(session.recoveryCandidate(room));
}

TEST(EditorSession, ACleanQuitRemovesTheSideFile)
{
    test::ScratchFolder scratch;
    EditorSession session(optionsIn(scratch));
    session.saveAs(scratch.file("room.json"));
    addNamed(session, "x");
    session.autosaveNow();
    ASSERT_TRUE(fs::exists(session.autosavePath()));
    session.closeCleanly(); // the user chose "discard" on quit
    EXPECT_FALSE(fs::exists(session.autosavePath()));
    // Replacing the document (new scene, after the question) removes it too.
    session.autosaveNow();
    const std::string side = session.autosavePath();
    session.newScene();
    EXPECT_FALSE(fs::exists(side));
    EXPECT_EQ(session.title(), "untitled");
}

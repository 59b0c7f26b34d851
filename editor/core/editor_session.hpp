#pragma once
// The document the editor works on, with its file: new / open / save / save as, the "modified"
// marker, autosave to a side file and recovery after a crash (docs/editor.md, "Files, autosave
// and recovery"). Nothing here draws; the app asks and shows.
//
// The session owns the SceneDocument and its CommandStack. open(), newScene(), recover() and a
// save as into another folder replace them (generation() changes): views, selections and
// anything else subscribed to the old document must be rebuilt over document().
#include <lumis/scene/document/commands.hpp>
#include <lumis/scene/document/document_file.hpp>
#include <lumis/scene/document/scene_document.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

using SessionClock = std::chrono::steady_clock;

struct SessionOptions {
    std::string default_materials = "materials"; // the material folder of new scenes and of scenes that name none
    std::chrono::seconds autosave_interval{60};  // while modified; 0 turns autosave off
    // Where a scene that was never saved autosaves ("<folder>/untitled-<pid>.autosave.json");
    // empty: <temp>/lumis-editor-recovery.
    std::string recovery_folder;
    SceneDocumentLoadOptions load; // for open()
};

// A side file left by a session that did not end cleanly.
struct RecoveryCandidate {
    std::string autosave_path; // the side file
    std::string scene_path;    // the scene it belongs to; empty for a scene never saved
    std::filesystem::file_time_type autosave_time{};
    std::filesystem::file_time_type scene_time{}; // epoch when the scene file is missing
};

class EditorSession {
public:
    explicit EditorSession(SessionOptions options = {});
    ~EditorSession(); // leaves the side file (a crash is indistinguishable); closeCleanly() removes it
    EditorSession(const EditorSession&) = delete;
    EditorSession& operator=(const EditorSession&) = delete;

    SceneDocument& document() { return *document_; }
    const SceneDocument& document() const { return *document_; }
    CommandStack& commands() { return *commands_; }
    const SessionOptions& options() const { return options_; }
    // Changes each time document() is replaced by another object.
    std::uint64_t generation() const { return generation_; }

    // ---- Files. Each throws lumis::Error naming the file and what was wrong; on any failure the
    // session keeps the document it had, unchanged, with its modified marker.
    // An empty scene, never saved; its assets may be anywhere (it has no folder yet). Saved into
    // a folder, paths that climb out of it are written with "..", and opening that file needs
    // options().load.allow_assets_outside_scene_folder (this session's save as allows it).
    void newScene();
    void open(const std::string& path);
    // Saves to path() atomically (saveSceneDocument: the old file stays whole on failure) and
    // marks the document clean; removes the side file. Throws when path() is empty (save as).
    void save();
    // Saves to `path` and binds the session to it. Into the scene's own folder (or for a scene
    // without relative asset paths) the undo history stays; into another folder the relative
    // asset paths are rebased and the scene is reopened from the written file (generation()
    // changes, and the history starts anew there).
    void saveAs(const std::string& path);
    const std::string& path() const { return path_; } // empty for a scene never saved
    bool modified() const;
    // "room.json •" when modified, "room.json" when not; "untitled" for a scene never saved.
    std::string title() const;
    // Quit, new and open must ask first (save / discard / cancel).
    bool needsSaveConfirmation() const { return modified(); }
    // The last error of save, autosave or open ("" after a success), for a status line.
    const std::string& lastError() const { return last_error_; }

    // ---- Autosave. Writes the side file atomically when the document is modified and the
    // interval has passed since the last autosave or the last clean point. Never throws: a
    // failure goes to lastError() and is tried again after the next interval. True when written.
    bool autosaveIfDue(SessionClock::time_point now);
    void autosaveNow(); // throws lumis::Error when the side file cannot be written
    // "<folder>/<stem>.autosave.json" beside the scene, or the recovery folder's untitled file.
    std::string autosavePath() const;
    // A clean quit: removes the side file (after a save or a "discard" answer).
    void closeCleanly();

    // ---- Recovery (on start, or before opening `scene_path`).
    // The side file of `scene_path` when it exists and is newer than the scene (or the scene is
    // gone); nullopt otherwise.
    std::optional<RecoveryCandidate> recoveryCandidate(const std::string& scene_path) const;
    // Side files of scenes never saved, in the recovery folder, newest first.
    std::vector<RecoveryCandidate> untitledRecoveryCandidates() const;
    // Opens the side file as a modified document bound to the candidate's scene path (or
    // untitled). The side file stays until the next clean save or clean quit.
    void recover(const RecoveryCandidate& candidate);
    // Removes the side file (the user chose the scene as it is on disk).
    static void discardRecovery(const RecoveryCandidate& candidate);

    // The side file a scene path autosaves to (static: also for files not open).
    static std::string autosavePathFor(const std::string& scene_path);

private:
    void replace(SceneDocument document, std::string path, bool modified);
    void removeSideFile();
    std::string recoveryFolder() const;

    SessionOptions options_;
    std::unique_ptr<SceneDocument> document_;
    std::unique_ptr<CommandStack> commands_;
    std::string path_;
    std::string untitled_side_; // this session's side file while untitled
    bool forced_modified_ = false; // recovered: modified though no command ran
    std::uint64_t generation_ = 0;
    std::optional<SessionClock::time_point> last_autosave_;
    std::string last_error_;
    std::string side_written_; // the side file this session wrote last ("" if none)
};

} // namespace lumis::editor

#include <editor/core/editor_session.hpp>

#include <lumis/core/error.hpp>
#include <lumis/core/io/file_io.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <system_error>

namespace lumis::editor {

namespace fs = std::filesystem;

namespace {

constexpr const char* kSideSuffix = ".autosave.json";
constexpr const char* kUntitledPrefix = "untitled-";

// The folder relative asset paths of `document` resolve against (the working directory for a
// scene never saved), as the document writer compares them.
fs::path assetFolder(const SceneDocument& document)
{
    const fs::path folder = fs::path(document.file()).parent_path();
    std::error_code ignored;
    return fs::weakly_canonical(fs::absolute(folder.empty() ? fs::path(".") : folder), ignored);
}

fs::path folderOf(const std::string& path)
{
    const fs::path folder = fs::path(path).parent_path();
    std::error_code ignored;
    return fs::weakly_canonical(fs::absolute(folder.empty() ? fs::path(".") : folder), ignored);
}

// Whether saving into another folder rewrites any asset path (relative ones are rebased).
bool hasRelativeAssets(const SceneDocument& document)
{
    const auto relative = [](const std::string& p) { return !p.empty() && fs::path(p).is_relative(); };
    const SceneSettings& s = document.settings();
    if (relative(s.frame) || relative(s.panorama) || relative(s.real_mesh) || relative(s.materials))
        return true;
    bool any = false;
    document.forEachNode([&](const Node& n) {
        any = any || (n.model && relative(n.model->path)) || (n.script && relative(n.script->path));
    });
    return any;
}

bool endsWith(const std::string& s, const std::string& suffix)
{
    return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

} // namespace

EditorSession::EditorSession(SessionOptions options) : options_(std::move(options)) { newScene(); }

EditorSession::~EditorSession() = default;

std::string EditorSession::recoveryFolder() const
{
    if (!options_.recovery_folder.empty())
        return options_.recovery_folder;
    std::error_code ec;
    const fs::path temp = fs::temp_directory_path(ec);
    return ((ec ? fs::path("/tmp") : temp) / "lumis-editor-recovery").string();
}

void EditorSession::replace(SceneDocument document, std::string path, bool modified)
{
    // The old document's side file goes: replacing it is the user's answer (saved or discarded).
    removeSideFile();
    commands_.reset(); // it refers to the old document
    document_ = std::make_unique<SceneDocument>(std::move(document));
    commands_ = std::make_unique<CommandStack>(*document_);
    path_ = std::move(path);
    forced_modified_ = modified;
    last_autosave_.reset();
    side_written_.clear();
    ++generation_;
    if (path_.empty()) {
        const auto stamp = std::chrono::duration_cast<std::chrono::milliseconds>(
                               std::chrono::system_clock::now().time_since_epoch())
                               .count();
        // pid, time and a count: two sessions of one process started in the same millisecond
        // (a test, or a second window) must not share a side file.
        static std::atomic<unsigned> sessions{0};
        untitled_side_ = (fs::path(recoveryFolder()) /
                          (std::string(kUntitledPrefix) + std::to_string(::getpid()) + "-" + std::to_string(stamp) + "-" +
                           std::to_string(sessions++) + kSideSuffix))
                             .string();
    } else {
        untitled_side_.clear();
    }
}

void EditorSession::newScene()
{
    MaterialLibrary library;
    try {
        library = loadMaterialLibrary(options_.default_materials);
    } catch (const Error& e) {
        last_error_ = std::string("cannot start a new scene: ") + e.what();
        throw Error(last_error_);
    }
    SceneDocument doc(std::move(library), options_.default_materials);
    // A scene never saved has no folder to keep its assets in: any path is its own choice
    // (the rule is there for scenes from elsewhere, which open() reads).
    doc.setAssetsOutsideFolderAllowed(true);
    replace(std::move(doc), {}, false);
    last_error_.clear();
}

void EditorSession::open(const std::string& path)
{
    try {
        SceneDocument doc = loadSceneDocument(path, options_.default_materials, options_.load);
        replace(std::move(doc), path, false);
    } catch (const Error& e) {
        last_error_ = std::string("cannot open ") + path + ": " + e.what();
        throw Error(last_error_);
    }
    last_error_.clear();
}

bool EditorSession::modified() const { return forced_modified_ || !commands_->isClean(); }

std::string EditorSession::title() const
{
    const std::string name = path_.empty() ? "untitled" : fs::path(path_).filename().string();
    return modified() ? name + " \xE2\x80\xA2" : name; // U+2022 BULLET
}

void EditorSession::save()
{
    if (path_.empty()) {
        last_error_ = "the scene has no file yet: use Save As to choose one";
        throw Error(last_error_);
    }
    try {
        saveSceneDocument(*document_, path_);
    } catch (const Error& e) {
        last_error_ = std::string("not saved: ") + e.what() + " (the file on disk is as it was; the scene stays modified)";
        throw Error(last_error_);
    }
    commands_->markClean();
    forced_modified_ = false;
    removeSideFile();
    last_autosave_.reset();
    last_error_.clear();
}

void EditorSession::saveAs(const std::string& path)
{
    if (path.empty()) {
        last_error_ = "Save As: no file name given";
        throw Error(last_error_);
    }
    // The undo history stays unless the asset paths change (rebased for another folder).
    const bool keep_document = folderOf(path) == assetFolder(*document_) || !hasRelativeAssets(*document_);
    try {
        saveSceneDocument(*document_, path);
    } catch (const Error& e) {
        last_error_ = std::string("not saved: ") + e.what() + " (the scene stays modified and bound to " +
                      (path_.empty() ? std::string("no file") : path_) + ")";
        throw Error(last_error_);
    }
    if (keep_document) {
        removeSideFile(); // the old path's side file
        side_written_.clear();
        document_->setFile(path);
        path_ = path;
        untitled_side_.clear();
        commands_->markClean();
        forced_modified_ = false;
        last_autosave_.reset();
        last_error_.clear();
        return;
    }
    // Another folder: the written file has the asset paths rebased; reopen it so the document's
    // paths are relative to where it now lives.
    std::optional<SceneDocument> reopened;
    try {
        reopened.emplace(loadSceneDocument(path, options_.default_materials, options_.load));
    } catch (const Error&) {
        // The rebased paths may climb out of the new folder ("../models/ball.glb"): they are the
        // same files the scene used, written by us, so they are allowed for this document.
        SceneDocumentLoadOptions outside = options_.load;
        outside.allow_assets_outside_scene_folder = true;
        try {
            reopened.emplace(loadSceneDocument(path, options_.default_materials, outside));
        } catch (const Error& e) {
            last_error_ = "saved to " + path + " but could not reopen it (" + e.what() +
                          "); the editor stays on " + (path_.empty() ? std::string("the untitled scene") : path_);
            throw Error(last_error_);
        }
    }
    replace(std::move(*reopened), path, false);
    last_error_.clear();
}

std::string EditorSession::autosavePathFor(const std::string& scene_path)
{
    const fs::path p(scene_path);
    return (p.parent_path() / (p.stem().string() + kSideSuffix)).string();
}

std::string EditorSession::autosavePath() const { return path_.empty() ? untitled_side_ : autosavePathFor(path_); }

void EditorSession::autosaveNow()
{
    const std::string side = autosavePath();
    try {
        const fs::path folder = fs::path(side).parent_path();
        if (!folder.empty())
            fs::create_directories(folder);
        writeFileAtomically(side, sceneDocumentJson(*document_, folder.empty() ? "." : folder.string()));
    } catch (const std::exception& e) { // lumis::Error, or filesystem_error from the folder
        last_error_ = std::string("autosave failed: ") + e.what();
        throw Error(last_error_);
    }
    side_written_ = side;
}

bool EditorSession::autosaveIfDue(SessionClock::time_point now)
{
    // The interval counts from the last autosave, or from when the document was last seen clean.
    if (options_.autosave_interval.count() <= 0 || !modified() || !last_autosave_) {
        last_autosave_ = now;
        return false;
    }
    if (now - *last_autosave_ < options_.autosave_interval)
        return false;
    last_autosave_ = now;
    try {
        autosaveNow();
    } catch (const Error&) {
        return false; // lastError() says why; tried again after the next interval
    }
    return true;
}

void EditorSession::removeSideFile()
{
    std::error_code ignored;
    if (!side_written_.empty())
        fs::remove(side_written_, ignored);
    const std::string side = autosavePath();
    if (!side.empty())
        fs::remove(side, ignored);
    side_written_.clear();
}

void EditorSession::closeCleanly() { removeSideFile(); }

std::optional<RecoveryCandidate> EditorSession::recoveryCandidate(const std::string& scene_path) const
{
    RecoveryCandidate c;
    c.scene_path = scene_path;
    c.autosave_path = autosavePathFor(scene_path);
    std::error_code ec;
    if (!fs::is_regular_file(c.autosave_path, ec))
        return std::nullopt;
    c.autosave_time = fs::last_write_time(c.autosave_path, ec);
    if (ec)
        return std::nullopt;
    const auto scene_time = fs::last_write_time(scene_path, ec);
    c.scene_time = ec ? fs::file_time_type::min() : scene_time;
    if (c.autosave_time <= c.scene_time)
        return std::nullopt; // the scene was saved after it: the side file is stale
    return c;
}

std::vector<RecoveryCandidate> EditorSession::untitledRecoveryCandidates() const
{
    std::vector<RecoveryCandidate> out;
    std::error_code ec;
    for (fs::directory_iterator it(recoveryFolder(), ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (name.rfind(kUntitledPrefix, 0) != 0 || !endsWith(name, kSideSuffix) || it->path().string() == untitled_side_)
            continue;
        std::error_code file_ec;
        if (!it->is_regular_file(file_ec))
            continue;
        RecoveryCandidate c;
        c.autosave_path = it->path().string();
        c.autosave_time = fs::last_write_time(it->path(), file_ec);
        c.scene_time = fs::file_time_type::min();
        out.push_back(std::move(c));
    }
    std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.autosave_time > b.autosave_time; });
    return out;
}

void EditorSession::recover(const RecoveryCandidate& candidate)
{
    SceneDocumentLoadOptions load = options_.load;
    // An untitled scene's side file lives in the recovery folder: its assets are elsewhere.
    if (candidate.scene_path.empty())
        load.allow_assets_outside_scene_folder = true;
    try {
        SceneDocument doc = loadSceneDocument(candidate.autosave_path, options_.default_materials, load);
        if (!candidate.scene_path.empty())
            doc.setFile(candidate.scene_path); // beside its side file: the same asset folder
        replace(std::move(doc), candidate.scene_path, true);
    } catch (const Error& e) {
        last_error_ = std::string("cannot recover ") + candidate.autosave_path + ": " + e.what();
        throw Error(last_error_);
    }
    if (candidate.scene_path.empty())
        untitled_side_ = candidate.autosave_path; // autosaves go on into it
    side_written_ = candidate.autosave_path;      // a clean save or quit removes it
    last_error_.clear();
}

void EditorSession::discardRecovery(const RecoveryCandidate& candidate)
{
    std::error_code ignored;
    fs::remove(candidate.autosave_path, ignored);
}

} // namespace lumis::editor

#pragma once
// A small file browser (ImGui 1.86 has none): a folder's entries filtered by extension, a path
// field to type a name, OK / Cancel. One dialog at a time; what it was opened for tells the
// caller what to do with the answer.
#include <optional>
#include <string>
#include <vector>

namespace lumis::editor {

enum class FilePurpose { Open, SaveAs, AddModel, LoadPreset, SavePreset };

class FileDialog {
public:
    // `extensions` like ".json" (empty: every file); `folder` where it starts; `name` prefilled.
    void open(FilePurpose purpose, std::string title, std::vector<std::string> extensions, std::string folder,
              std::string name = {});
    bool isOpen() const { return open_; }
    FilePurpose purpose() const { return purpose_; }
    // Draws the dialog while it is open; the chosen path once, when the user confirms.
    std::optional<std::string> draw();

private:
    bool open_ = false, opened_now_ = false;
    FilePurpose purpose_ = FilePurpose::Open;
    std::string title_, folder_, name_;
    std::vector<std::string> extensions_;
};

} // namespace lumis::editor

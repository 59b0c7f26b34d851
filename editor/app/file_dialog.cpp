#include "file_dialog.hpp"

#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <filesystem>
#include <system_error>

namespace lumis::editor {
namespace fs = std::filesystem;

void FileDialog::open(FilePurpose purpose, std::string title, std::vector<std::string> extensions, std::string folder,
                      std::string name)
{
    purpose_ = purpose;
    title_ = std::move(title);
    extensions_ = std::move(extensions);
    std::error_code ec;
    folder_ = fs::absolute(folder.empty() ? fs::path(".") : fs::path(folder), ec).lexically_normal().string();
    name_ = std::move(name);
    open_ = opened_now_ = true;
}

std::optional<std::string> FileDialog::draw()
{
    if (!open_)
        return std::nullopt;
    const std::string id = title_ + "##file_dialog";
    if (opened_now_) {
        ImGui::OpenPopup(id.c_str());
        opened_now_ = false;
    }
    std::optional<std::string> chosen;
    ImGui::SetNextWindowSize(ImVec2(560, 420), ImGuiCond_Appearing);
    if (!ImGui::BeginPopupModal(id.c_str(), nullptr)) {
        open_ = false;
        return std::nullopt;
    }
    ImGui::TextUnformatted(folder_.c_str());
    if (ImGui::Button("Up"))
        folder_ = fs::path(folder_).parent_path().string();
    ImGui::BeginChild("entries", ImVec2(0, -ImGui::GetFrameHeightWithSpacing() * 2), true);
    std::error_code ec;
    std::vector<fs::directory_entry> entries;
    for (const fs::directory_entry& entry : fs::directory_iterator(folder_, fs::directory_options::skip_permission_denied, ec))
        entries.push_back(entry);
    std::sort(entries.begin(), entries.end(), [](const auto& a, const auto& b) {
        if (a.is_directory() != b.is_directory())
            return a.is_directory();
        return a.path().filename() < b.path().filename();
    });
    for (const fs::directory_entry& entry : entries) {
        const std::string name = entry.path().filename().string();
        if (entry.is_directory()) {
            if (ImGui::Selectable((name + "/").c_str(), false, ImGuiSelectableFlags_DontClosePopups))
                folder_ = entry.path().string();
            continue;
        }
        const std::string extension = entry.path().extension().string();
        if (!extensions_.empty() && std::find(extensions_.begin(), extensions_.end(), extension) == extensions_.end())
            continue;
        if (ImGui::Selectable(name.c_str(), name == name_, ImGuiSelectableFlags_DontClosePopups |
                                                               ImGuiSelectableFlags_AllowDoubleClick)) {
            name_ = name;
            if (ImGui::IsMouseDoubleClicked(0))
                chosen = (fs::path(folder_) / name_).string();
        }
    }
    ImGui::EndChild();
    ImGui::SetNextItemWidth(-1);
    const bool entered = ImGui::InputText("##name", &name_, ImGuiInputTextFlags_EnterReturnsTrue);
    if ((ImGui::Button("OK") || entered) && !name_.empty())
        chosen = fs::path(name_).is_absolute() ? name_ : (fs::path(folder_) / name_).string();
    ImGui::SameLine();
    if (ImGui::Button("Cancel")) {
        open_ = false;
        ImGui::CloseCurrentPopup();
    }
    if (chosen) {
        open_ = false;
        ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
    return chosen;
}

} // namespace lumis::editor

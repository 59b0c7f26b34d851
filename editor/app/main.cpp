// lumis-editor: the AR scene and material editor (docs/editor.md).
#include "cli_options.hpp"
#include "editor_app.hpp"

#include <lumis/core/error.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv)
{
    using namespace lumis::editor;
    EditorOptions options;
    try {
        options = parseEditorOptions(std::vector<std::string>(argv + 1, argv + argc));
    } catch (const UsageError& e) {
        std::fprintf(stderr, "lumis-editor: %s\n%s", e.what(), editorUsage());
        return 2;
    }
    if (options.help) {
        std::fputs(editorUsage(), stdout);
        return 0;
    }
    try {
        return runEditor(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "lumis-editor: %s\n", e.what());
        return 1;
    }
}

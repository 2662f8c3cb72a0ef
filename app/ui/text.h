#pragma once
// Text helpers every view uses: the monospace font for prompts and completions, and
// coloured text that wraps (errors, verdicts).
#include <string>
#include <string_view>

#include <imgui.h>

namespace gpm {
class ViewHost;
}

namespace gpm::ui {

// `text` in the monospace font, wrapped at the window's edge; with `wrap` false its
// lines stay whole (the pane scrolls sideways).
void MonoText(const ViewHost& host, std::string_view text, bool wrap = true);
// Coloured text wrapped at the current wrap position (the window's edge if none).
void WrappedText(const ImVec4& colour, std::string_view text);
// A small "Copy" button that puts `text` on the clipboard and says so in the status
// line ("copied the prompt: 380 characters"); true when clicked.
bool CopyButton(ViewHost& host, const std::string& text, const std::string& what, const char* label = "Copy");

}  // namespace gpm::ui

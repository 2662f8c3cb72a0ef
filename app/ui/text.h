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
// `text` with each line cut with "…" to fit `room` pixels (at a UTF-8 character
// boundary); "" when not even the ellipsis fits.
std::string FitText(const std::string& text, float room);
// A selectable whose label is cut to the width left (FitText); hovered, a cut label
// shows the whole as a tooltip (a tooltip the caller sets after it replaces that).
// `id` keeps the item's identity whatever is shown. True when clicked.
bool FittedSelectable(const std::string& label, const std::string& id, bool selected, ImGuiSelectableFlags flags = 0);
// A small "Copy" button that puts `text` on the clipboard and says so in the status
// line ("copied the prompt: 380 characters"); true when clicked.
bool CopyButton(ViewHost& host, const std::string& text, const std::string& what, const char* label = "Copy");

}  // namespace gpm::ui

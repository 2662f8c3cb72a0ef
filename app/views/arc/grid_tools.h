#pragma once
// The painting tools shared by "Answer yourself" (the test output) and the task
// editor (any grid of a task): a palette, brush or bucket, the grid's size, Clear,
// Undo and Redo, and the grid that a press paints. Items are recorded for tests as
// PREFIX/colour/N, PREFIX/fill, PREFIX/rows, PREFIX/cols, PREFIX/clear, PREFIX/undo,
// PREFIX/redo and PREFIX/grid.
#include <cstdint>
#include <string>

#include <imgui.h>

#include "app/views/arc/human_answer.h"
#include "widgets/grid_view.h"

namespace gpm {

// Palette, Brush (B) / Fill (F) / Select (S), rows x cols, Clear, Undo, Redo (the
// caller may go on with SameLine). Recorded also as PREFIX/brush and PREFIX/select.
void GridToolbar(const std::string& prefix, PaintTool& tool, GridEditor& editor);
// The grid being painted, fitted in `box`: a press paints (one undo step a stroke)
// or fills.
void PaintableGrid(const std::string& prefix, const char* caption, PaintTool& tool, GridEditor& editor, ImVec2 box,
                   const widgets::GridViewOptions& options);
// The keys of the tools while a grid is painted: digits pick a colour (and fill a
// selection), B / F / S the brush, the bucket and Select, Ctrl+Z / Ctrl+Shift+Z undo
// and redo; with a selection Delete clears it, Ctrl+C / Ctrl+V copy and paste it.
// `typing`: a text field has the keyboard.
void GridToolKeys(PaintTool& tool, GridEditor& editor, bool typing);

}  // namespace gpm

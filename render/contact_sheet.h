#pragma once
// A contact sheet: a grid of thumbnails, each with a label and a verdict mark below it
// and a coloured frame (green solved, red not solved, grey no answer), under a title
// line; drawn on the CPU (a box filter, stb_truetype with DejaVu Sans) so that
// it needs no GL context. `gpm export --sheet` writes one beside its HTML index.
#include <string>
#include <vector>

#include "render/backend.h"

namespace gpm::render {

// None: no run named (no mark); Unscored: answered, but the task has no expected output.
enum class SheetVerdict { None, Solved, Wrong, NoAnswer, Unscored };

struct SheetCell {
    Image image;        // the thumbnail, or any size (scaled to the layout's); empty = a blank box
    std::string label;  // e.g. "007bbfb7 · test 0"
    SheetVerdict verdict = SheetVerdict::None;
};

struct SheetLayout {
    int thumb_width = 320;  // pixels; the height follows the images' aspect
    int columns = 6;        // fewer when there are fewer cells
    int padding = 12;
    int label_height = 26;
    int title_line_height = 30;  // per line of the title ("\n" separates them)
};

// Where each thumbnail goes (tests check the layout): cell i at column i % columns,
// row i / columns.
struct SheetGeometry {
    int columns = 0, rows = 0, thumb_width = 0, thumb_height = 0, width = 0, height = 0;
    int padding = 0, title_height = 0, row_height = 0;  // row_height: thumbnail, label and padding
    int CellX(int i) const;
    int CellY(int i) const;  // top of the thumbnail
};
SheetGeometry LayoutSheet(int cells, int image_width, int image_height, const SheetLayout& layout,
                          int title_lines = 1);

// The sheet. Cells already of the thumbnail's size (Thumbnail, as the export makes
// them one at a time) are copied; others are scaled to it.
// An empty `cells` gives the title alone; a title line too long for the sheet is cut
// with "…".
Image ComposeSheet(const std::vector<SheetCell>& cells, const std::string& title, const SheetLayout& layout = {});

// Scales down: each pixel the mean of the source box it covers (3-5 ms from 1280x800).
Image Thumbnail(const Image& image, int width, int height);

}  // namespace gpm::render

#pragma once
// A person's answer to an ARC test input, painted in the window ("answer yourself"),
// scored and stored exactly as a model's: the editor below holds the grid being
// painted with its undo history, and HumanModel hands the finished grids to the ARC
// sweep as if a model had written them, so the run's records, scores and listings
// are those of any other run, with the model name "human". No ImGui here.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tasks/core/grid.h"
#include "tasks/model/model.h"

namespace gpm {

inline constexpr const char* kHumanModel = "human";
inline constexpr int kMaxArcSide = 30;  // ARC grids are at most 30 x 30

// A rectangle of cells: the corners a drag started and ended at, in any order.
struct CellRect {
    int row0 = 0, col0 = 0, row1 = 0, col1 = 0;
    int Top() const { return std::min(row0, row1); }
    int Bottom() const { return std::max(row0, row1); }
    int Left() const { return std::min(col0, col1); }
    int Right() const { return std::max(col0, col1); }
    bool Contains(int row, int col) const { return row >= Top() && row <= Bottom() && col >= Left() && col <= Right(); }
};

// What a press on a painted grid does: paint this colour, fill with it, or select
// cells (and drag them elsewhere).
enum class PaintMode { Brush, Fill, Select };

struct PaintTool {
    std::uint8_t colour = 1;
    PaintMode mode = PaintMode::Brush;
    // Select: the selected cells, the cell a drag that moves them started at, whether
    // a drag is drawing a new selection, and what Ctrl+C copied.
    std::optional<CellRect> selection;
    std::optional<std::pair<int, int>> move_from;
    bool selecting = false;
    std::optional<Grid> clipboard;
};

class GridEditor {
public:
    explicit GridEditor(Grid start = Grid(3, 3));
    const Grid& Current() const { return m_grid; }

    // A stroke (press, drag, release) is one undo step however many cells it paints.
    void BeginStroke();
    void Paint(int row, int col, std::uint8_t colour);
    void EndStroke() { m_in_stroke = false; }
    // Flood fill of the 4-connected cells of (row, col)'s colour.
    void Fill(int row, int col, std::uint8_t colour);
    // Keeps the overlapping cells; new ones are 0. Sides are clamped to 1..30.
    void Resize(int rows, int cols);
    void Set(const Grid& grid);  // copy the input, clear: one undo step
    // Select and move, one undo step each (parts outside the grid are left out).
    void FillRect(const CellRect& rect, std::uint8_t colour);
    // The cells move by (rows, cols); those they leave become 0.
    void MoveRect(const CellRect& rect, int rows, int cols);
    Grid Copy(const CellRect& rect) const;
    void Paste(const Grid& clip, int row, int col);  // its top-left cell at (row, col)

    bool CanUndo() const { return !m_undo.empty(); }
    bool CanRedo() const { return !m_redo.empty(); }
    void Undo();
    void Redo();

private:
    void Remember();  // the grid before a change, for Undo
    Grid m_grid;
    std::vector<Grid> m_undo, m_redo;
    bool m_in_stroke = false;
};

// Answers each query with the grid painted for it (matched by the query grid); a
// query nobody answered is an error, so it is never scored as a wrong answer.
class HumanModel : public Model {
public:
    explicit HumanModel(std::vector<std::pair<Grid, Grid>> answers) : m_answers(std::move(answers)) {}
    std::string Name() const override { return kHumanModel; }
    bool IsBaseline() const override { return false; }
    std::vector<Completion> Complete(const CompletionRequest& request) override;

private:
    std::vector<std::pair<Grid, Grid>> m_answers;  // (test input, answer)
};

}  // namespace gpm

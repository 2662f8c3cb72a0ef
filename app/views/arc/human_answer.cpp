#include "app/views/arc/human_answer.h"

#include <algorithm>

namespace gpm {

GridEditor::GridEditor(Grid start) : m_grid(std::move(start)) {}

void GridEditor::Remember() {
    m_undo.push_back(m_grid);
    m_redo.clear();
}

void GridEditor::BeginStroke() {
    if (!m_in_stroke) Remember();
    m_in_stroke = true;
}

void GridEditor::Paint(int row, int col, std::uint8_t colour) {
    if (row < 0 || col < 0 || row >= m_grid.rows || col >= m_grid.cols) return;
    if (!m_in_stroke) Remember();
    m_grid.At(row, col) = colour;
}

void GridEditor::Fill(int row, int col, std::uint8_t colour) {
    if (row < 0 || col < 0 || row >= m_grid.rows || col >= m_grid.cols) return;
    const std::uint8_t from = m_grid.At(row, col);
    if (from == colour) return;
    Remember();
    std::vector<std::pair<int, int>> todo{{row, col}};
    while (!todo.empty()) {
        const auto [r, c] = todo.back();
        todo.pop_back();
        if (r < 0 || c < 0 || r >= m_grid.rows || c >= m_grid.cols || m_grid.At(r, c) != from) continue;
        m_grid.At(r, c) = colour;
        todo.insert(todo.end(), {{r + 1, c}, {r - 1, c}, {r, c + 1}, {r, c - 1}});
    }
}

void GridEditor::Resize(int rows, int cols) {
    rows = std::clamp(rows, 1, kMaxArcSide);
    cols = std::clamp(cols, 1, kMaxArcSide);
    if (rows == m_grid.rows && cols == m_grid.cols) return;
    Remember();
    Grid resized(rows, cols);
    for (int r = 0; r < std::min(rows, m_grid.rows); ++r)
        for (int c = 0; c < std::min(cols, m_grid.cols); ++c) resized.At(r, c) = m_grid.At(r, c);
    m_grid = std::move(resized);
}

void GridEditor::Set(const Grid& grid) {
    if (grid == m_grid) return;
    Remember();
    m_grid = grid;
}

void GridEditor::FillRect(const CellRect& rect, std::uint8_t colour) {
    Grid next = m_grid;
    for (int r = std::max(0, rect.Top()); r <= std::min(rect.Bottom(), m_grid.rows - 1); ++r)
        for (int c = std::max(0, rect.Left()); c <= std::min(rect.Right(), m_grid.cols - 1); ++c) next.At(r, c) = colour;
    Set(next);
}

void GridEditor::MoveRect(const CellRect& rect, int rows, int cols) {
    if (rows == 0 && cols == 0) return;
    const Grid moved = Copy(rect);
    Grid next = m_grid;
    for (int r = std::max(0, rect.Top()); r <= std::min(rect.Bottom(), m_grid.rows - 1); ++r)
        for (int c = std::max(0, rect.Left()); c <= std::min(rect.Right(), m_grid.cols - 1); ++c) next.At(r, c) = 0;
    GridEditor placed(next);
    placed.Paste(moved, std::max(0, rect.Top()) + rows, std::max(0, rect.Left()) + cols);
    Set(placed.Current());
}

Grid GridEditor::Copy(const CellRect& rect) const {
    const int top = std::max(0, rect.Top()), left = std::max(0, rect.Left());
    const int bottom = std::min(rect.Bottom(), m_grid.rows - 1), right = std::min(rect.Right(), m_grid.cols - 1);
    if (bottom < top || right < left) return Grid(0, 0);
    Grid clip(bottom - top + 1, right - left + 1);
    for (int r = top; r <= bottom; ++r)
        for (int c = left; c <= right; ++c) clip.At(r - top, c - left) = m_grid.At(r, c);
    return clip;
}

void GridEditor::Paste(const Grid& clip, int row, int col) {
    Grid next = m_grid;
    for (int r = 0; r < clip.rows; ++r)
        for (int c = 0; c < clip.cols; ++c) {
            const int to_r = row + r, to_c = col + c;
            if (to_r >= 0 && to_c >= 0 && to_r < m_grid.rows && to_c < m_grid.cols) next.At(to_r, to_c) = clip.At(r, c);
        }
    Set(next);
}

void GridEditor::Undo() {
    if (m_undo.empty()) return;
    m_redo.push_back(std::move(m_grid));
    m_grid = std::move(m_undo.back());
    m_undo.pop_back();
    m_in_stroke = false;
}

void GridEditor::Redo() {
    if (m_redo.empty()) return;
    m_undo.push_back(std::move(m_grid));
    m_grid = std::move(m_redo.back());
    m_redo.pop_back();
}

std::vector<Completion> HumanModel::Complete(const CompletionRequest& request) {
    Completion c;
    const auto it = request.structured
                        ? std::find_if(m_answers.begin(), m_answers.end(),
                                       [&](const auto& a) { return a.first == request.structured->query; })
                        : m_answers.end();
    if (it == m_answers.end() || !request.structured->encode_answer) {
        c.error = "not answered: paint an answer for this test input first";
        c.error_kind = ErrorKind::Other;
        c.finish_reason = "error";
    } else {
        c.text = request.structured->encode_answer(it->second);
        c.finish_reason = "stop";
    }
    return std::vector<Completion>(static_cast<size_t>(std::max(1, request.samples)), c);
}

}  // namespace gpm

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

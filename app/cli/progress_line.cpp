#include "app/cli/progress_line.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>

namespace gpm {

ProgressLine::ProgressLine(bool quiet, Piped piped)
    : m_tty(isatty(fileno(stderr))), m_on(!quiet && (m_tty || piped == Piped::EveryFiveSeconds)) {}

void ProgressLine::Show(const std::string& text, bool last) {
    if (!m_on) return;
    const auto now = std::chrono::steady_clock::now();
    const bool due = now - m_last >= std::chrono::milliseconds(m_tty ? 100 : 5000);
    if (!due && !last) return;  // m_on: a terminal, or a pipe that wants the lines
    m_last = now;
    if (!m_tty) {
        std::fprintf(stderr, "%s\n", text.c_str());
        return;
    }
    const int width = std::fprintf(stderr, "\r%s", text.c_str()) - 1;
    m_width = std::max(m_width, width);
}

void ProgressLine::Clear() {
    if (m_on && m_tty && m_width > 0) std::fprintf(stderr, "\r%*s\r", m_width, "");
    m_width = 0;
}

double ProgressLine::Seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
}

}  // namespace gpm

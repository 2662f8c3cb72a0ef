#pragma once
// The progress line of every sweep command, on stderr. On a terminal it is rewritten
// in place ("\r") at most every 100 ms, so that a fast model is not slowed by the
// terminal; elsewhere it is silent, or with Piped::EveryFiveSeconds a plain line every
// 5 s and the final count (for logs of long runs). --quiet silences it everywhere.
#include <chrono>
#include <string>

namespace gpm {

class ProgressLine {
public:
    enum class Piped { Silent, EveryFiveSeconds };
    explicit ProgressLine(bool quiet, Piped piped = Piped::Silent);

    // `text` replaces the line unless the last one is too recent; `last` (the final
    // count) is always shown, on a terminal and, with EveryFiveSeconds, in a pipe.
    void Show(const std::string& text, bool last = false);
    // Removes the line, so that what follows starts on a clean line.
    void Clear();
    double Seconds() const;  // since the line was made

private:
    bool m_tty;
    bool m_on;
    int m_width = 0;  // of the longest line shown, which Clear overwrites
    const std::chrono::steady_clock::time_point m_start = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point m_last = m_start;
};

}  // namespace gpm

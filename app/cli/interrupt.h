#pragma once
// Ctrl+C during a sweep command: the first one sets a flag the sweep checks before
// each item (the items in flight finish and are stored, the run is marked
// cancelled); a second one ends the process at once. The previous handler comes
// back when the scope ends.
#include <atomic>
#include <csignal>
#include <string>

namespace gpm {

class InterruptScope {
public:
    // `command` names the command in the message, e.g. "gpm eval arc".
    explicit InterruptScope(const std::string& command);
    ~InterruptScope();
    InterruptScope(const InterruptScope&) = delete;
    InterruptScope& operator=(const InterruptScope&) = delete;

    // Set by the first Ctrl+C; a SweepControl's cancel flag.
    static const std::atomic<bool>& Flag();

private:
    void (*m_previous)(int) = SIG_DFL;
};

}  // namespace gpm

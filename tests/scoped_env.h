#pragma once
// Sets (or, with nullptr, removes) an environment variable for a scope and puts back
// what was there before, so that a test leaves the suite's environment as it found it
// (the ui suite runs a second time with GPM_OFFSCREEN=osmesa).
#include <cstdlib>
#include <optional>
#include <string>

namespace gpm::test {

class ScopedEnv {
public:
    ScopedEnv(const char* name, const char* value) : m_name(name) {
        if (const char* old = std::getenv(name)) m_old = old;
        Set(value);
    }
    ~ScopedEnv() { Set(m_old ? m_old->c_str() : nullptr); }
    ScopedEnv(const ScopedEnv&) = delete;
    ScopedEnv& operator=(const ScopedEnv&) = delete;

    void Set(const char* value) {
        if (value) setenv(m_name.c_str(), value, 1);
        else unsetenv(m_name.c_str());
    }

private:
    std::string m_name;
    std::optional<std::string> m_old;
};

}  // namespace gpm::test

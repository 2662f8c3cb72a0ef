#pragma once
// Numbers as people read them in the UI and the CLI: counts with thousands
// separators (16238 -> "16,238"), a mean with its spread ("12.3 ± 4.5"), and a
// value as a person typed it ("0.25", "600", not std::to_string's "0.250000").
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace gpm {

inline std::string Typed(double value) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", value);
    return text;
}

inline std::string WithCommas(long long n) {
    const std::string digits = std::to_string(n < 0 ? -n : n);
    std::string out;
    for (size_t i = 0; i < digits.size(); ++i) {
        if (i > 0 && (digits.size() - i) % 3 == 0) out += ',';
        out += digits[i];
    }
    return n < 0 ? "-" + out : out;
}

// NaN for no values.
inline double MeanOf(const std::vector<double>& values) {
    if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    for (double v : values) sum += v;
    return sum / static_cast<double>(values.size());
}

// The sample standard deviation (n - 1), 0 for fewer than two values.
inline double SampleSd(const std::vector<double>& values) {
    if (values.size() < 2) return 0.0;
    const double mean = MeanOf(values);
    double squares = 0;
    for (double v : values) squares += (v - mean) * (v - mean);
    return std::sqrt(squares / static_cast<double>(values.size() - 1));
}

// "12.3 ± 4.5": the mean and the sample standard deviation, as the paper reports
// results over alphabets; "-" for no values.
inline std::string FormatMeanSd(const std::vector<double>& values) {
    if (values.empty()) return "-";
    char buffer[48];
    std::snprintf(buffer, sizeof buffer, "%.1f \u00B1 %.1f", MeanOf(values), SampleSd(values));
    return buffer;
}

}  // namespace gpm

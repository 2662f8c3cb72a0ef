#include "app/sweep/pcfg_spread_table.h"

#include "tasks/core/number_text.h"

namespace gpm {
namespace {

// Right-aligned in `width` columns; "±" is two bytes but one column.
std::string Pad(const std::string& text, size_t width) {
    size_t columns = 0;
    for (unsigned char c : text) columns += (c & 0xC0) != 0x80;
    return std::string(columns < width ? width - columns : 0, ' ') + text;
}

}  // namespace

std::string FormatPcfgSpreadTable(const std::vector<PcfgSummary>& runs, const std::vector<int>& ks,
                                  const std::vector<int>& ws) {
    constexpr size_t kWidth = 13;  // "100.0 ± 100.0" at most
    std::string out = "  k\\w";
    for (int w : ws) out += Pad(std::to_string(w), kWidth);
    out += '\n';
    for (int k : ks) {
        out += Pad(std::to_string(k), 5);
        for (int w : ws) {
            std::vector<double> rates;
            if (w < k)
                for (const PcfgSummary& summary : runs) {
                    const PcfgCellSummary* cell = summary.Find(k, w);
                    if (cell && cell->tasks > 0) rates.push_back(cell->Accuracy());
                }
            out += Pad(FormatMeanSd(rates), kWidth);
        }
        out += '\n';
    }
    return out;
}

}  // namespace gpm

#pragma once
// The colours of the original ARC testing interface (docs/ARCHITECTURE.md), so users recognise
// the grids and tests can check pixels.
#include <imgui.h>

namespace gpm::widgets {

inline constexpr ImU32 kArcPalette[10] = {
    IM_COL32(0x00, 0x00, 0x00, 255),  // 0 black
    IM_COL32(0x00, 0x74, 0xD9, 255),  // 1 blue
    IM_COL32(0xFF, 0x41, 0x36, 255),  // 2 red
    IM_COL32(0x2E, 0xCC, 0x40, 255),  // 3 green
    IM_COL32(0xFF, 0xDC, 0x00, 255),  // 4 yellow
    IM_COL32(0xAA, 0xAA, 0xAA, 255),  // 5 grey
    IM_COL32(0xF0, 0x12, 0xBE, 255),  // 6 magenta
    IM_COL32(0xFF, 0x85, 0x1B, 255),  // 7 orange
    IM_COL32(0x7F, 0xDB, 0xFF, 255),  // 8 sky
    IM_COL32(0x87, 0x0C, 0x25, 255),  // 9 maroon
};
inline constexpr const char* kArcColourNames[10] = {"black", "blue",    "red",    "green", "yellow",
                                                    "grey",  "magenta", "orange", "sky",   "maroon"};

inline ImU32 ArcColour(int symbol) {
    return symbol >= 0 && symbol < 10 ? kArcPalette[symbol] : IM_COL32(0x40, 0x40, 0x40, 255);
}
inline const char* ArcColourName(int symbol) {
    return symbol >= 0 && symbol < 10 ? kArcColourNames[symbol] : "?";
}

}  // namespace gpm::widgets

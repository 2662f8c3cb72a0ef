#include "tasks/improve/listing_parse.h"

namespace gpm {

namespace {

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r'; }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }

// The numbers of one item, separated by blanks; false when anything else is in it.
bool ReadNumbers(std::string_view item, std::vector<int>& out) {
    out.clear();
    size_t i = 0;
    while (i < item.size()) {
        if (IsBlank(item[i])) {
            ++i;
            continue;
        }
        const size_t start = i;
        int value = 0;
        while (i < item.size() && IsDigit(item[i]) && i - start < 9) value = value * 10 + (item[i++] - '0');
        if (i == start || (i < item.size() && !IsBlank(item[i]))) return false;
        out.push_back(value);
    }
    return true;
}

bool ParseLine(std::string_view line, int& dims, ListingLine& out, bool& trailing_comma, std::string& why) {
    out = ListingLine{};
    trailing_comma = false;
    const size_t colon = line.find(':');
    if (colon != std::string_view::npos) {
        std::vector<int> label;
        if (!ReadNumbers(line.substr(0, colon), label) || label.size() != 1) {
            why = "the label before ':' is not one number";
            return false;
        }
        out.label = label[0];
        line.remove_prefix(colon + 1);
    }
    std::vector<int> numbers;
    size_t i = 0;
    int index = 0;
    while (i <= line.size()) {
        const size_t comma = line.find(',', i);
        const size_t end = comma == std::string_view::npos ? line.size() : comma;
        const std::string_view item = line.substr(i, end - i);
        ++index;
        if (!ReadNumbers(item, numbers)) {
            why = "item " + std::to_string(index) + " \"" + std::string(item) + "\" is not numbers";
            return false;
        }
        if (numbers.empty()) {
            // Only the end of a line may be empty: the ", " a query ends with.
            if (comma != std::string_view::npos || index == 1) {
                why = "item " + std::to_string(index) + " is empty";
                return false;
            }
            trailing_comma = true;
        } else if (numbers.size() == 1 && dims != 1) {
            out.trajectory.actions.push_back(numbers[0]);
        } else {
            if (dims == 0) dims = static_cast<int>(numbers.size());
            if (static_cast<int>(numbers.size()) != dims) {
                why = "item " + std::to_string(index) + " has " + std::to_string(numbers.size()) +
                      " numbers, states have " + std::to_string(dims);
                return false;
            }
            out.trajectory.states.insert(out.trajectory.states.end(), numbers.begin(), numbers.end());
        }
        if (comma == std::string_view::npos) break;
        i = comma + 1;
    }
    out.trajectory.dims = dims;
    return true;
}

}  // namespace

std::optional<ParsedListing> ParseImproveListing(std::string_view prompt, std::string* why) {
    std::vector<std::string_view> lines;
    size_t start = 0;
    while (start <= prompt.size()) {
        const size_t nl = prompt.find('\n', start);
        if (nl == std::string_view::npos) {
            lines.push_back(prompt.substr(start));
            break;
        }
        lines.push_back(prompt.substr(start, nl - start));
        start = nl + 1;
    }
    auto fail = [&](size_t line, const std::string& reason) -> std::optional<ParsedListing> {
        if (why) *why = "line " + std::to_string(line + 1) + ": " + reason;
        return std::nullopt;
    };
    // The query fixes the state size: its first item is always a state.
    int dims = 0;
    ParsedListing listing;
    std::string reason;
    bool trailing = false;
    if (lines.back().find_first_not_of(" \t\r") == std::string_view::npos) return fail(lines.size() - 1, "the query is empty");
    if (!ParseLine(lines.back(), dims, listing.query, trailing, reason)) return fail(lines.size() - 1, reason);
    if (listing.query.trajectory.states.empty()) return fail(lines.size() - 1, "the query has no state");
    listing.asks_action = trailing;
    for (size_t i = 0; i + 1 < lines.size(); ++i) {
        if (lines[i].find_first_not_of(" \t\r") == std::string_view::npos) continue;
        ListingLine line;
        bool ignored = false;
        if (!ParseLine(lines[i], dims, line, ignored, reason)) return fail(i, reason);
        listing.context.push_back(std::move(line));
    }
    return listing;
}

}  // namespace gpm

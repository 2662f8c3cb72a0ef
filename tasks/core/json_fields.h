#pragma once
// Reading a JSON object field by field with errors that name where the problem is:
//   "scene.json: arc.test: expected an integer 0..9, got "two"".
// Every getter marks its key as known; RejectUnknown() then refuses typos such as
// "tsak", which would otherwise be silently ignored.
#include <set>
#include <string>
#include <vector>
#include <string_view>

#include <nlohmann/json.hpp>

namespace gpm {

class JsonFields {
public:
    // `where` prefixes messages, e.g. "scene.json: arc". Throws InputError if `object`
    // is not a JSON object.
    JsonFields(const nlohmann::json& object, std::string where);

    bool Has(std::string_view key) const;
    // The raw value, or nullptr when absent (marks the key as known).
    const nlohmann::json* Get(std::string_view key);
    std::string String(std::string_view key, const std::string& fallback);
    long long Integer(std::string_view key, long long fallback, long long min, long long max);
    double Number(std::string_view key, double fallback, double min, double max);
    bool Boolean(std::string_view key, bool fallback);
    // An array of strings; absent gives an empty one.
    std::vector<std::string> StringArray(std::string_view key);
    // Sub-object reader; throws if present and not an object. Absent gives an empty one.
    JsonFields Object(std::string_view key);
    // "scene.json: arc.order" for messages about a field's contents.
    std::string Path(std::string_view key) const;
    // Where this object is: "scene.json: arc".
    const std::string& Where() const { return m_where; }

    void RejectUnknown() const;

private:
    nlohmann::json m_object;
    std::string m_where;
    std::set<std::string, std::less<>> m_known;
};

// "a string", "an integer", "an array", ... for messages.
std::string JsonTypeName(const nlohmann::json& value);

}  // namespace gpm

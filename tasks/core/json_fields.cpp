#include "tasks/core/json_fields.h"

#include <cmath>

#include "tasks/core/error.h"

namespace gpm {

std::string JsonTypeName(const nlohmann::json& v) {
    if (v.is_null()) return "null";
    if (v.is_boolean()) return "a boolean";
    if (v.is_number_integer() || v.is_number_unsigned()) return "an integer";
    if (v.is_number()) return "a number";
    if (v.is_string()) return "a string";
    if (v.is_array()) return "an array";
    return "an object";
}

JsonFields::JsonFields(const nlohmann::json& object, std::string where)
    : m_object(object), m_where(std::move(where)) {
    if (!m_object.is_object()) throw InputError(m_where + ": expected an object, got " + JsonTypeName(m_object));
}

std::string JsonFields::Path(std::string_view key) const {
    // "file.json" + "arc" -> "file.json: arc"; "file.json: arc" + "test" -> "file.json: arc.test"
    const bool at_file = m_where.find(": ") == std::string::npos;
    return m_where + (at_file ? ": " : ".") + std::string(key);
}

bool JsonFields::Has(std::string_view key) const { return m_object.contains(key); }

const nlohmann::json* JsonFields::Get(std::string_view key) {
    m_known.insert(std::string(key));
    auto it = m_object.find(key);
    return it == m_object.end() ? nullptr : &*it;
}

std::string JsonFields::String(std::string_view key, const std::string& fallback) {
    const nlohmann::json* v = Get(key);
    if (!v) return fallback;
    if (!v->is_string()) throw InputError(Path(key) + ": expected a string, got " + JsonTypeName(*v));
    return v->get<std::string>();
}

std::vector<std::string> JsonFields::StringArray(std::string_view key) {
    std::vector<std::string> out;
    const nlohmann::json* v = Get(key);
    if (!v) return out;
    if (!v->is_array()) throw InputError(Path(key) + ": expected an array of strings, got " + JsonTypeName(*v));
    for (size_t i = 0; i < v->size(); ++i) {
        const auto& item = (*v)[i];
        if (!item.is_string())
            throw InputError(Path(key) + "[" + std::to_string(i) + "]: expected a string, got " + JsonTypeName(item));
        out.push_back(item.get<std::string>());
    }
    return out;
}

long long JsonFields::Integer(std::string_view key, long long fallback, long long min, long long max) {
    const nlohmann::json* v = Get(key);
    if (!v) return fallback;
    const std::string expected = "expected an integer " + std::to_string(min) + ".." + std::to_string(max);
    if (!v->is_number_integer() && !v->is_number_unsigned())
        throw InputError(Path(key) + ": " + expected + ", got " + JsonTypeName(*v));
    if (v->is_number_unsigned() && v->get<unsigned long long>() > static_cast<unsigned long long>(max))
        throw InputError(Path(key) + ": " + expected + ", got " + v->dump());
    const long long n = v->get<long long>();
    if (n < min || n > max) throw InputError(Path(key) + ": " + expected + ", got " + std::to_string(n));
    return n;
}

double JsonFields::Number(std::string_view key, double fallback, double min, double max) {
    const nlohmann::json* v = Get(key);
    if (!v) return fallback;
    if (!v->is_number()) throw InputError(Path(key) + ": expected a number, got " + JsonTypeName(*v));
    const double x = v->get<double>();
    if (!std::isfinite(x) || x < min || x > max)
        throw InputError(Path(key) + ": expected a number in " + nlohmann::json(min).dump() + ".." +
                         nlohmann::json(max).dump() + ", got " + v->dump());
    return x;
}

bool JsonFields::Boolean(std::string_view key, bool fallback) {
    const nlohmann::json* v = Get(key);
    if (!v) return fallback;
    if (!v->is_boolean()) throw InputError(Path(key) + ": expected true or false, got " + JsonTypeName(*v));
    return v->get<bool>();
}

JsonFields JsonFields::Object(std::string_view key) {
    const nlohmann::json* v = Get(key);
    return JsonFields(v ? *v : nlohmann::json::object(), Path(key));
}

void JsonFields::RejectUnknown() const {
    for (const auto& [key, value] : m_object.items()) {
        (void)value;
        if (!m_known.count(key)) throw InputError(Path(key) + ": unknown field");
    }
}

}  // namespace gpm

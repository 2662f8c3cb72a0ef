#include "app/models/panel_server_config.h"

#include <cstdio>

namespace gpm {

OpenAiConfig PanelServerConfig(const ModelSettings& m) {
    OpenAiConfig c;
    c.server = ParseServerKind(m.preset).value_or(ServerKind::OpenAi);  // "custom": the plain protocol
    c.base_url = m.base_url.empty() ? PresetBaseUrl(c.server) : m.base_url;
    c.model = m.name.rfind("openai:", 0) == 0 ? m.name.substr(7) : "";
    c.endpoint = m.endpoint == "chat" ? EndpointKind::Chat : EndpointKind::Completions;
    c.api_key_env = m.api_key_env;
    c.request_timeout_s = kPanelCallTimeoutS;
    c.total_timeout_s = kPanelCallTimeoutS + 5;
    c.max_retries = 0;
    return c;
}

ConnectionTest TestConnection(const ModelSettings& m) {
    const OpenAiConfig config = PanelServerConfig(m);
    OpenAiModel probe(config);
    ConnectionTest test;
    ModelListResult list;
    if (probe.Kind() == ServerKind::LlamaCpp) {
        const HealthResult health = probe.Health();
        test.ok = health.ok;
        test.line = health.ok ? "ok: " + health.status : "error: " + health.error;
        if (health.ok) list = probe.ListModels();
    } else {
        // The list is the health check: asked once.
        list = probe.ListModels();
        test.ok = list.ok();
        test.line = test.ok ? "ok (" + std::to_string(list.models.size()) + " models)" : "error: " + list.error;
        if (test.ok) test.line = "ok: " + test.line;
    }
    if (list.ok()) test.models = list.models;
    if (!test.ok) {
        char bound[160];
        std::snprintf(bound, sizeof bound,
                      " (Test connection asks once, %g s at most, no retry; runs use the timeout and retries above)",
                      config.request_timeout_s);
        test.line += bound;
    }
    return test;
}

ModelSpec PanelModelSpec(const ModelSettings& m) {
    ModelSpec spec;
    spec.name = m.name;
    spec.base_url = m.base_url;
    spec.endpoint = m.endpoint;
    spec.api_key_env = m.api_key_env;
    spec.concurrency = m.concurrency;
    spec.server = m.preset == "custom" ? "auto" : m.preset;
    spec.request_timeout_s = m.timeout_s;
    spec.retries = m.retries;
    return spec;
}

}  // namespace gpm

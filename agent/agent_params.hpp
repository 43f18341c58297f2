// The parameters of aerie-agent: every tuning constant of the autonomy stack, declared once with
// its YAML name, unit, range and description, bound to a field of AgentConfig (whose member
// initialisers are the defaults). `aerie-agent --params FILE` reads a file of them,
// `aerie-agent --print-params` prints the table; deploy/agent/params.yaml lists every one at its
// default.
#pragma once

#include <filesystem>

#include "agent/agent_node.hpp"
#include "protocol/params.hpp"

namespace aerie {

// The table (built once). The agent's id is not in it: it is the --id of the process.
const params::Table<AgentConfig>& agent_params();

// The parameters `file` gives, over `base`.
// @throws ConfigError (file:line:col, key) for an unknown key, a value of the wrong type or out
//         of range, or a file that cannot be read or parsed.
AgentConfig load_agent_params(const std::filesystem::path& file, AgentConfig base = {});

}  // namespace aerie

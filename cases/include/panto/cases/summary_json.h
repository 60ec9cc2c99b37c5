// summary.json: the typed summaries (summary.h) as JSON, written in this one place. The keys
// are documented in docs/file_formats.md.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "panto/cases/summary.h"

namespace panto {

nlohmann::json ToJson(const RunSummary& s);
nlohmann::json ToJson(const TrackSummary& s);
nlohmann::json ToJson(const TunnelRunSummary& s);
nlohmann::json ToJson(const FlowRunSummary& s);

// The run-directory protocol shared by `panto run`, `track`, `tunnel` and `flow`: Open
// (core/io.h: OpenRunDirectory) creates the directory and removes any old summary.json (a stale
// summary would vouch for a run that did not finish); Close writes the case as read to
// case.yaml and, last, the summary.
void CloseRunDirectory(const std::string& dir, const std::string& case_text,
                       const nlohmann::json& summary);

}  // namespace panto

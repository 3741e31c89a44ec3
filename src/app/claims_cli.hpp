#pragma once
// `vibrobed claims RUN... [--json] [--markdown FILE]`: which of the paper's claims the run folders reproduce
// (stats/claims.hpp holds the claims and their rules; this file loads the folders and prints the table).
#include <string>
#include <vector>

namespace vb::app {

// A RUN is a folder with fields/index.json (a run, a merged run, a reference), or a folder whose immediate
// subfolders are such runs (e.g. out/). Throws vb::Error before any work for a folder that is neither.
int claims_command(const std::vector<std::string>& dirs, bool json, const std::string& markdown);

}  // namespace vb::app

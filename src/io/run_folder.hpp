#pragma once
// Where a command may write (issue 27): an --out folder is a vibrobed run folder or nothing yet, an output
// file never replaces what a run reads, and a name a user typed holds no control characters.
#include <string>
#include <vector>

namespace vb::io {

// A vibrobed run folder: it holds run.lock, which every command that writes into a folder creates before
// anything else (io::RunLock), or, from versions before the lock, summary.json or checkpoint/.
bool is_run_folder(const std::string& dir);

// Refuses, naming `what` (e.g. "--out") and the fix, a folder that exists and is neither empty nor a run
// folder (a user's folder, /, a file), and a path holding control characters.
void check_out_folder(const std::string& dir, const std::string& what);

// Refuses an output file that is one of `inputs` (any spelling or link) or a file a run folder owns and reads
// back: its summary.json, scene.toml, plan.json, run.lock, log.csv, anything under its fields/ or
// checkpoint/.
void check_output_file(const std::string& path, const std::string& what,
                       const std::vector<std::string>& inputs = {});

// Refuses text with a NUL or another control character (a name or path typed by the user); `where` names it.
void check_printable(const std::string& text, const std::string& where);

}  // namespace vb::io

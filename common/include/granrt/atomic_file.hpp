#pragma once
// Crash-safe file output: write to "<dir>/.<name>.tmp-<pid>", flush + fsync,
// then rename over the final name. A killed run never leaves a truncated file
// under a final name; the previous version stays intact until the rename.
#include <string>

namespace granrt {

/// Write `content` to `path` atomically. Throws RunError on any I/O failure
/// (disk full, permission), leaving `path` untouched.
void write_file_atomic(const std::string& path, const std::string& content);

/// Temporary sibling name for `path` (same directory, so rename is atomic).
std::string temp_path_for(const std::string& path);

/// fsync + rename `tmp` onto `path`. Throws RunError on failure (tmp removed).
void commit_temp_file(const std::string& tmp, const std::string& path);

/// Read a whole file; throws InputError naming the file if unreadable.
std::string read_file(const std::string& path);

}  // namespace granrt

#pragma once
// Whole-file text I/O with errors that name the path (fcvio::Error).

#include <string>

namespace fcvio::io {

/// The whole file; throws fcvio::Error "cannot read 'path': ..." when it is
/// missing, a directory or unreadable.
std::string readTextFile(const std::string& path);

/// Writes `content` to "path.tmp" and renames it onto `path`, so readers never
/// see a half-written file. The directory must exist (no directories are
/// created); any failure throws fcvio::Error naming the path and removes the
/// temporary file. Used for YAML, JSON, CSV and trajectory files.
void writeTextAtomic(const std::string& path, const std::string& content);

}  // namespace fcvio::io

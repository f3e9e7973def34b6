// Where a write to a path lands. Writes go to a temporary file beside the target and are renamed
// over it, so a failed write never leaves a partial file; renaming over a symbolic link would
// replace the link itself, so the target is the file the link names (links to links followed),
// and the link is left in place.
#pragma once

#include <string>

namespace irad {

// `path` with any symbolic links at its end followed: the file a write should replace.
std::string writeTarget(const std::string& path);

// The temporary file a write to `path` goes through: beside writeTarget(path), so that the
// rename stays within one file system; unique per process.
std::string temporaryFor(const std::string& target);

}  // namespace irad

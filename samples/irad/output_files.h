// What irad checks about the files it will write before it does any work: that each has the
// extension of what is written into it, that no two are one file, and that each can be
// created. A failure of either kind leaves nothing written.
#pragma once

#include <string>
#include <vector>

namespace irad::cli {

struct OutputFile {
    std::string option;     // how the user named it: "-o", "--png", "-o (frame 3)"
    std::string path;
    std::string extension;  // ".exr", ".png"; empty: any (a directory)
};

// The file a write to `path` replaces, absolute, with "." and ".." resolved and symbolic links
// followed (irad writes through a link to the file it names, and leaves the link in place).
std::string resolvedOutput(const std::string& path);

// The usage errors: an output whose extension is not what irad writes into it, or two outputs
// that are one file after resolving. Empty when there is none.
std::string outputUsageError(const std::vector<OutputFile>& outputs);

// "<path>: cannot be written: <why>" for the first output that cannot be created (its directory
// missing or not writable, the path a directory); empty when all can. Tried by creating and
// removing a file beside each, so that read-only file systems and permissions are found too.
std::string outputWriteError(const std::vector<OutputFile>& outputs);

// The same for a directory irad will create (mkdir -p) when it has its results, and not before.
std::string directoryWriteError(const std::string& directory);

}  // namespace irad::cli

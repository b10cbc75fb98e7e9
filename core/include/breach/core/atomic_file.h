// Files: atomic output (write to a temporary file in the same folder, then rename over the target,
// so that a crash or an error never leaves a half-written result behind) and file-name helpers.
#pragma once

#include <functional>
#include <ostream>
#include <string>

namespace breach::core {

// Calls write(stream) on a temporary file next to `path`, then renames it to `path`. If write
// throws or the stream fails, the temporary file is removed, the target is left untouched and
// InputError (for unwritable paths) or the original exception propagates.
void WriteFileAtomically(const std::string& path, const std::function<void(std::ostream&)>& write,
                         bool binary = false);

// The extension without the dot, lower case ("gdf" for "hull.GDF"; empty if none).
std::string FileExtension(const std::string& path);

}  // namespace breach::core

#pragma once
// Where an installed uavrelay keeps its data. Binaries live in <prefix>/bin and their
// data in <prefix>/share/uavrelay (QoS profiles dds/, plot scripts plot/, example
// configurations configs/); the build tree has the same layout (build/<preset>/bin,
// build/<preset>/share/uavrelay), so the same lookup serves both.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <string>

namespace uavrelay::cli {

/// <prefix>/share/uavrelay, <prefix> being the parent of the running executable's
/// directory (/proc/self/exe; argv0 when /proc is not there).
[[nodiscard]] std::filesystem::path share_dir(const std::string& argv0);

/// A default data file given relative to a source checkout ("configs/missions/paper.yaml"):
/// the file itself when it exists relative to the working directory (running from a
/// checkout), else share_dir()/relative when that exists (an installed package), else
/// `relative` unchanged, so that the "file not found" error names what was looked for.
[[nodiscard]] std::string default_data_file(const std::string& relative, const std::string& argv0);

/// Writes `path` whole or not at all: `write` fills <path>.part, which is checked
/// (std::runtime_error naming the file when a write failed), closed and renamed over
/// `path`. A writer that crashes leaves the old file or none, never half of one, and
/// readers of a directory skip *.part.
void write_file_atomically(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write,
                           bool binary = false);

}  // namespace uavrelay::cli

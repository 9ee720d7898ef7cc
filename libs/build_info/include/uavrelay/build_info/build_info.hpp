#pragma once
// What was built: the project version and the git commit of the source tree at build
// time (regenerated on every build, so it never lags a commit). For provenance.
#include <string_view>

namespace uavrelay::build_info {

/// The project version (CMake's PROJECT_VERSION), e.g. "0.1.0".
[[nodiscard]] std::string_view version();
/// The commit (12 hex digits), with "+dirty" when the tree had uncommitted changes;
/// "unknown" when the source is not a git checkout (a tarball, a package build).
[[nodiscard]] std::string_view commit();

}  // namespace uavrelay::build_info

#pragma once
#include <string>

namespace articover {

/// Facts that every run manifest records: the binary's git revision, the host, the build type.
struct BuildInfo {
  std::string version;
  std::string git_revision;
  std::string host;
  std::string build_type;
};

BuildInfo GetBuildInfo();

}  // namespace articover

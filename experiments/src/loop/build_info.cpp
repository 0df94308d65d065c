#include "articover/experiments/build_info.h"

#include <unistd.h>

#include "articover_git_rev.h"  // generated at build time (cmake/GitRevision.cmake)

namespace articover {

BuildInfo GetBuildInfo() {
  BuildInfo info;
  info.version = "0.1.0";
  info.git_revision = ARTICOVER_GIT_REV;
  char host[256] = {0};
  if (gethostname(host, sizeof(host) - 1) == 0) info.host = host;
#ifdef NDEBUG
  info.build_type = "Release";
#else
  info.build_type = "Debug";
#endif
  return info;
}

}  // namespace articover

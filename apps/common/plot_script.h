// The matplotlib script an app runs (shared by hvs-fig2 and hvs-sweep). Each app's CMakeLists defines
// HVS_INSTALL_DATADIR (share) and HVS_SOURCE_PLOT_SCRIPT (the script in the source tree).
#pragma once

#include <string>

#include <sys/types.h>
#include <unistd.h>

namespace hvs_apps {

/// `given` if not empty; else `<exe dir>/../<datadir>/halleyvs/<name>` when the app runs installed; else the
/// source copy HVS_SOURCE_PLOT_SCRIPT (the app runs from the build tree).
inline std::string findPlotScript(const std::string &given, const std::string &name)
{
  if (!given.empty())
    return given;
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n > 0) {
    std::string dir(exe, static_cast<std::size_t>(n));
    dir = dir.substr(0, dir.find_last_of('/'));
    std::string installed = dir + "/../" HVS_INSTALL_DATADIR "/halleyvs/" + name;
    if (access(installed.c_str(), R_OK) == 0)
      return installed;
  }
  return HVS_SOURCE_PLOT_SCRIPT;
}

} // namespace hvs_apps

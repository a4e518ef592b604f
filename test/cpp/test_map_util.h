// Paths and file listing for the map model gtests.
#ifndef OSMAG_LLM_TEST_MAP_UTIL_H
#define OSMAG_LLM_TEST_MAP_UTIL_H

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#ifndef OSMAG_TEST_DATA_DIR
#error "OSMAG_TEST_DATA_DIR must be defined (cmake/map_model.cmake)"
#endif
#ifndef OSMAG_SHARED_MAPS_DIR
#define OSMAG_SHARED_MAPS_DIR ""
#endif
#ifndef OSMAG_DEMO_MAP
#define OSMAG_DEMO_MAP ""
#endif

namespace testutil
{

inline std::string dataDir(const std::string& sub = "")
{
  return sub.empty() ? std::string(OSMAG_TEST_DATA_DIR) : std::string(OSMAG_TEST_DATA_DIR) + "/" + sub;
}

inline bool isDir(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

inline bool isFile(const std::string& p)
{
  struct stat st;
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// Sorted full paths of the files in `dir` whose name ends with `suffix`.
inline std::vector<std::string> listFiles(const std::string& dir, const std::string& suffix)
{
  std::vector<std::string> out;
  DIR* d = ::opendir(dir.c_str());
  if (!d)
    return out;
  while (dirent* e = ::readdir(d))
  {
    const std::string n = e->d_name;
    if (n.size() >= suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0 && n[0] != '.')
      out.push_back(dir + "/" + n);
  }
  ::closedir(d);
  std::sort(out.begin(), out.end());
  return out;
}

inline std::string baseName(const std::string& p)
{
  const size_t s = p.rfind('/');
  return s == std::string::npos ? p : p.substr(s + 1);
}

inline std::string readFile(const std::string& p)
{
  std::ifstream f(p, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

inline std::string sharedMapsDir()
{
  return OSMAG_SHARED_MAPS_DIR;
}

inline std::string demoMap()
{
  return OSMAG_DEMO_MAP;
}

}  // namespace testutil

#endif  // OSMAG_LLM_TEST_MAP_UTIL_H

// The command-line tools' check of the files they are about to write (osmag_render, osmag_plan), before any work:
// an output may not be one of the tool's inputs (the same file, also through a link), not a directory nor in a
// missing one, not the same file as another output of the same run, and may be asked to end in an extension. Each
// problem is one line naming the option and the path.
#ifndef OSMAG_LLM_TOOLS_TOOL_OUTPUTS_H
#define OSMAG_LLM_TOOLS_TOOL_OUTPUTS_H

#include <sys/stat.h>

#include <string>
#include <utility>
#include <vector>

namespace osmag
{
namespace tools
{

/// True when both paths exist and are the same file (device and inode: links and "./" spellings included).
inline bool sameFile(const std::string& a, const std::string& b)
{
  struct stat sa, sb;
  return ::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0 && sa.st_dev == sb.st_dev &&
         sa.st_ino == sb.st_ino;
}

/// What is wrong with writing `outputs` (option, path) given `inputs` (what, path), or "" when nothing is: an output
/// that is an input, a directory (an existing one, a path ending in '/', or "DIR/.pgm" / "DIR/.yaml" of a prefix
/// "DIR/"), in a directory that does not exist, the same file as an earlier output, or (`ext` not empty) a name
/// not ending in `ext` (any case).
inline std::string outputProblem(const std::vector<std::pair<std::string, std::string>>& outputs,
                                 const std::vector<std::pair<std::string, std::string>>& inputs,
                                 const std::string& ext = std::string())
{
  for (size_t i = 0; i < outputs.size(); ++i)
  {
    const std::string& opt = outputs[i].first;
    const std::string& path = outputs[i].second;
    struct stat st;
    const size_t slash = path.rfind('/');
    if (path.empty() || slash == path.size() - 1 || path.compare(slash + 1, std::string::npos, ".pgm") == 0 ||
        path.compare(slash + 1, std::string::npos, ".yaml") == 0 ||
        (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)))
      return opt + " " + path + ": needs a file name, not a directory";
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode))
      return opt + " " + path + ": no directory " + dir;
    std::string tail = path.size() >= ext.size() ? path.substr(path.size() - ext.size()) : std::string();
    for (char& c : tail)
      c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    if (!ext.empty() && tail != ext)
      return opt + " " + path + ": the file name must end in " + ext;
    for (const auto& in : inputs)
      if (path == in.second || sameFile(path, in.second))
        return opt + " " + path + ": is the " + in.first + " (an input); refusing to overwrite it";
    for (size_t j = 0; j < i; ++j)
      if (path == outputs[j].second || sameFile(path, outputs[j].second))
        return opt + " " + path + ": is also written as " + outputs[j].first + "; give them different names";
  }
  return "";
}

}  // namespace tools
}  // namespace osmag

#endif  // OSMAG_LLM_TOOLS_TOOL_OUTPUTS_H

#include "osmag_llm/map/errors.h"

namespace osmag
{

std::string MapError::format(const std::string& message, const std::string& file, int line,
                             const std::string& element)
{
  std::string where = file.empty() ? std::string("<map>") : file;
  if (line > 0)
    where += ":" + std::to_string(line);
  if (!element.empty())
    where += ": " + element;
  return where + ": " + message;
}

MapError::MapError(const std::string& message, const std::string& file, int line, const std::string& element)
  : std::runtime_error(format(message, file, line, element))
  , message_(message)
  , file_(file)
  , line_(line)
  , element_(element)
{
}

std::string MapWarning::str() const
{
  std::string out;
  if (line > 0)
    out += "line " + std::to_string(line) + ": ";
  if (!element.empty())
    out += element + ": ";
  return out + message + " [" + code + "]";
}

}  // namespace osmag

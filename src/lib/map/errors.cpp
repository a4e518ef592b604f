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
  // A value quoted from the file may hold a line break (ref='1&#10;x'): written as \n, \r, so the error is one
  // line (the Python model's MapError does the same).
  const std::string text = where + ": " + message;
  std::string out;
  out.reserve(text.size());
  for (char c : text)
  {
    if (c == '\n')
      out += "\\n";
    else if (c == '\r')
      out += "\\r";
    else
      out += c;
  }
  return out;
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

#include "xml_io.h"

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <utility>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "osmag_llm/map/errors.h"
#include "pycompat.h"
#include "xml_namespaces.h"
#include "xml_prescan.h"

namespace osmag
{
namespace detail
{

// ============================================================================================== file reading
std::string readFileLimited(const std::string& path, std::size_t max_bytes)
{
  // Only regular files: opened non-blocking (a FIFO never blocks the open), then checked with fstat.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0)
    throw MapError(std::string("cannot read file: ") + std::strerror(errno), path);
  struct stat st;
  if (::fstat(fd, &st) != 0)
  {
    const int e = errno;
    ::close(fd);
    throw MapError(std::string("cannot read file: ") + std::strerror(e), path);
  }
  if (!S_ISREG(st.st_mode))
  {
    const char* kind = S_ISDIR(st.st_mode)    ? "a directory"
                       : S_ISFIFO(st.st_mode) ? "a FIFO"
                       : S_ISCHR(st.st_mode)  ? "a character device"
                       : S_ISBLK(st.st_mode)  ? "a block device"
                       : S_ISSOCK(st.st_mode) ? "a socket"
                                              : "not a regular file";
    ::close(fd);
    throw MapError(std::string("not a regular file (") + kind + "): osmAG maps are read from regular files only",
                   path);
  }
  if (static_cast<unsigned long long>(st.st_size) > static_cast<unsigned long long>(max_bytes))
  {
    ::close(fd);
    throw MapError("file is " + std::to_string(static_cast<long long>(st.st_size)) + " bytes, over the limit of " +
                       std::to_string(static_cast<unsigned long long>(max_bytes)) + " bytes (max_bytes)",
                   path);
  }
  std::string data;
  data.reserve(static_cast<size_t>(st.st_size));
  char buf[65536];
  while (true)
  {
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0)
    {
      if (errno == EINTR)
        continue;
      const int e = errno;
      ::close(fd);
      throw MapError(std::string("cannot read file: ") + std::strerror(e), path);
    }
    if (n == 0)
      break;
    data.append(buf, static_cast<size_t>(n));
    if (data.size() > max_bytes)  // grew while we read it
    {
      ::close(fd);
      throw MapError("file is over the limit of " + std::to_string(static_cast<unsigned long long>(max_bytes)) +
                         " bytes (max_bytes)",
                     path);
    }
  }
  ::close(fd);
  return data;
}

// ============================================================================================== encoding, declaration
// (the lexical pre-scan, class PreScan, is in xml_prescan.cpp)
namespace
{

// windows-1252 0x80..0x9F (0 = undefined)
const unsigned short kCp1252[32] = { 0x20AC, 0,      0x201A, 0x0192, 0x201E, 0x2026, 0x2020, 0x2021,
                                     0x02C6, 0x2030, 0x0160, 0x2039, 0x0152, 0,      0x017D, 0,
                                     0,      0x2018, 0x2019, 0x201C, 0x201D, 0x2022, 0x2013, 0x2014,
                                     0x02DC, 0x2122, 0x0161, 0x203A, 0x0153, 0,      0x017E, 0x0178 };

std::string lower(std::string v)
{
  for (char& c : v)
    if (c >= 'A' && c <= 'Z')
      c = static_cast<char>(c - 'A' + 'a');
  return v;
}

/// The XML declaration at s[start] ("<?xml" + blank or '?'), parsed as strictly as libxml2: version first
/// ("1." digits), then optionally encoding (an EncName), then standalone (yes | no), then "?>".  Returns the
/// position after "?>" and the encoding ("" when none).  Line numbers: the declaration must be on the first lines.
size_t parseDeclaration(const std::string& s, size_t start, std::string* encoding, const std::string& path)
{
  size_t p = start + 5;
  auto lineAt = [&](size_t q) {
    int line = 1;
    for (size_t k = 0; k < q && k < s.size(); ++k)
      line += s[k] == '\n';
    return line;
  };
  auto fail = [&](const std::string& msg, size_t q) {
    throw MapError(std::string(kNotWellFormed) + msg, path, lineAt(q));
  };
  auto blanks = [&]() {
    const size_t q = p;
    while (p < s.size() && isXmlSpace(s[p]))
      ++p;
    return p > q;
  };
  // Eq and a quoted value; returns the value
  auto quoted = [&](const char* what) {
    blanks();
    if (p >= s.size() || s[p] != '=')
      fail(std::string("Malformed declaration expecting ") + what, p);
    ++p;
    blanks();
    if (p >= s.size() || (s[p] != '"' && s[p] != '\''))
      fail(std::string("Malformed declaration expecting ") + what, p);
    const char q = s[p++];
    const size_t e = s.find(q, p);
    if (e == std::string::npos)
      fail("String not closed expecting \" or '", s.size());
    const std::string v = s.substr(p, e - p);
    p = e + 1;
    return v;
  };
  bool sp = blanks();
  if (s.compare(p, 7, "version") != 0)
    fail("Malformed declaration expecting version", p);
  if (!sp)
    fail("Blank needed after '<?xml'", p);
  p += 7;
  const std::string version = quoted("version");
  {
    // VersionNum: '1.' [0-9]*  (libxml2: another leading digit is an unsupported version, anything else an error)
    const bool shape = version.size() >= 2 && version[0] >= '0' && version[0] <= '9' && version[1] == '.' &&
                       version.find_first_not_of("0123456789", 2) == std::string::npos;
    if (!shape)
      fail("String not closed expecting \" or '", p);
    if (version[0] != '1')
      fail("Unsupported version '" + version + "'", p);
  }
  encoding->clear();
  sp = blanks();
  if (s.compare(p, 8, "encoding") == 0)
  {
    if (!sp)
      fail("Blank needed here", p);
    p += 8;
    *encoding = quoted("encoding");
    const std::string& e = *encoding;
    bool ok = !e.empty() && ((e[0] >= 'A' && e[0] <= 'Z') || (e[0] >= 'a' && e[0] <= 'z'));
    for (size_t k = 1; ok && k < e.size(); ++k)
      ok = (e[k] >= 'A' && e[k] <= 'Z') || (e[k] >= 'a' && e[k] <= 'z') || (e[k] >= '0' && e[k] <= '9') ||
           e[k] == '.' || e[k] == '_' || e[k] == '-';
    if (!ok)
      fail("Invalid XML encoding name", p);
    sp = blanks();
  }
  if (s.compare(p, 10, "standalone") == 0)
  {
    if (!sp)
      fail("Blank needed here", p);
    p += 10;
    const std::string v = quoted("standalone");
    if (v != "yes" && v != "no")
      fail("standalone accepts only 'yes' or 'no'", p);
    blanks();
  }
  if (s.compare(p, 2, "?>") != 0)
    fail("parsing XML declaration: '?>' expected", p);
  return p + 2;
}

}  // namespace

XmlDoc parseXml(const std::string& input, const std::string& path)
{
  if (input.find_first_not_of(" \t\n\r\v\f") == std::string::npos)
    throw MapError("empty file", path);
  {
    // _refuse_doctype: a DOCTYPE before the first "<osm" (any case), on the raw bytes, before parsing
    const size_t osm = input.find("<osm");
    const size_t head = osm == std::string::npos ? input.size() : osm;
    for (size_t i = 0; i + 9 <= head; ++i)
    {
      if (input[i] != '<' || input[i + 1] != '!')
        continue;
      static const char kDoctype[] = "DOCTYPE";
      bool match = true;
      for (size_t k = 0; k < 7 && match; ++k)
      {
        char c = input[i + 2 + k];
        if (c >= 'a' && c <= 'z')
          c = static_cast<char>(c - 'a' + 'A');
        match = c == kDoctype[k];
      }
      if (match)
      {
        int line = 1;
        for (size_t k = 0; k < i; ++k)
          line += input[k] == '\n';
        throw MapError("DOCTYPE/DTD is not allowed in osmAG files (entities are never expanded)", path, line,
                       "<!DOCTYPE>");
      }
    }
  }

  // ---- encoding: UTF-8 (with or without BOM), US-ASCII, ISO-8859-1, windows-1252
  const std::string* data = &input;
  std::string converted;
  size_t start = 0;
  if (input.size() >= 2 && ((input[0] == '\xFE' && input[1] == '\xFF') || (input[0] == '\xFF' && input[1] == '\xFE')))
    throw MapError(std::string(kNotWellFormed) + "UTF-16 input is not supported (the C++ model reads UTF-8, "
                   "US-ASCII, ISO-8859-1 and windows-1252)", path, 1);
  if (input.size() >= 2 && (input[0] == '\0' || input[1] == '\0'))
    throw MapError(std::string(kNotWellFormed) + "UTF-16/UTF-32 input is not supported (the C++ model reads "
                   "UTF-8, US-ASCII, ISO-8859-1 and windows-1252)", path, 1);
  if (const void* nul = std::memchr(input.data(), '\0', input.size()))
  {
    // before the encoding and the UTF-8 check, as xml_io.py's _refuse_nul: the same error at the same line
    const size_t at = static_cast<size_t>(static_cast<const char*>(nul) - input.data());
    throw MapError(std::string(kNotWellFormed) + "invalid character value 0x0", path,
                   1 + static_cast<int>(std::count(input.begin(), input.begin() + static_cast<long>(at), '\n')));
  }
  if (input.compare(0, 3, "\xEF\xBB\xBF") == 0)
    start = 3;
  size_t body = start;
  bool ascii = false;
  if (input.compare(start, 5, "<?xml") == 0 && input.size() > start + 5 &&
      (isXmlSpace(input[start + 5]) || input[start + 5] == '?'))
  {
    std::string enc;
    body = parseDeclaration(input, start, &enc, path);
    if (!enc.empty())
    {
      const std::string e = lower(enc);
      const bool latin1 = e == "iso-8859-1" || e == "iso8859-1" || e == "iso_8859-1" || e == "latin1" ||
                          e == "latin-1" || e == "l1";
      const bool cp1252 = e == "windows-1252" || e == "cp1252";
      ascii = e == "us-ascii" || e == "ascii";
      if (latin1 || cp1252)
      {
        if (start)
          throw MapError(std::string(kNotWellFormed) + "Document labelled " + enc + " but has a UTF-8 BOM", path, 1);
        converted.reserve(input.size() + input.size() / 8);
        for (size_t i = 0; i < input.size(); ++i)
        {
          const unsigned char c = static_cast<unsigned char>(input[i]);
          if (c < 0x80)
            converted.push_back(static_cast<char>(c));
          else if (cp1252 && c < 0xA0)
          {
            if (!kCp1252[c - 0x80])
              throw MapError(std::string(kNotWellFormed) + "byte 0x" + "89ABCDEF"[(c >> 4) - 8] +
                                 "0123456789ABCDEF"[c & 15] + " is undefined in windows-1252",
                             path, 1 + static_cast<int>(std::count(input.begin(), input.begin() + i, '\n')));
            appendUtf8(&converted, kCp1252[c - 0x80]);
          }
          else
            appendUtf8(&converted, c);
        }
        data = &converted;  // same length up to the declaration's end: `body` stays valid
      }
      else if (e != "utf-8" && e != "utf8" && !ascii)
      {
        throw MapError(std::string(kNotWellFormed) + "Unsupported encoding " + enc +
                           " (the C++ model reads UTF-8, US-ASCII, ISO-8859-1 and windows-1252)",
                       path, 1, "<?xml?>");
      }
    }
  }
  const std::string& s = *data;

  // ---- characters
  size_t bad = 0;
  if (ascii)
  {
    for (size_t i = start; i < s.size(); ++i)  // after a UTF-8 BOM (libxml2 reads the rest as declared)
      if (static_cast<unsigned char>(s[i]) >= 0x80)
      {
        int line = 1;
        for (size_t k = 0; k < i; ++k)
          line += s[k] == '\n';
        throw MapError(std::string(kNotWellFormed) + "Document labelled US-ASCII has a non-ASCII byte", path, line);
      }
  }
  if (!py::validUtf8(s, &bad))
  {
    int line = 1;
    for (size_t i = 0; i < bad; ++i)
      line += s[i] == '\n';
    throw MapError(std::string(kNotWellFormed) + "Input is not proper UTF-8, indicate encoding !", path, line);
  }
  for (size_t i = 0, word_end = 0; i < s.size(); ++i)
  {
    if (i >= word_end && i + 8 <= s.size())
    {
      // eight bytes at once when none is below 0x20 (tab and line breaks included) and none is 0xEF: the classic
      // "has a byte less than n" / "has a zero byte" word tests, exact as to whether any byte qualifies; else
      // these eight bytes one by one
      uint64_t w;
      std::memcpy(&w, s.data() + i, 8);
      const uint64_t ones = 0x0101010101010101ULL, highs = 0x8080808080808080ULL;
      const uint64_t e = w ^ (0xEF * ones);
      if (((((w - 0x20 * ones) & ~w) | ((e - ones) & ~e)) & highs) == 0)
      {
        i += 7;
        continue;
      }
      word_end = i + 8;
    }
    const unsigned char c = static_cast<unsigned char>(s[i]);
    const bool ctrl = c < 0x20 && c != '\t' && c != '\n' && c != '\r';
    const bool nonchar =
        c == 0xEF && i + 2 < s.size() && s[i + 1] == '\xBF' && (s[i + 2] == '\xBE' || s[i + 2] == '\xBF');
    if (ctrl || nonchar)
    {
      int line = 1;
      for (size_t k = 0; k < i; ++k)
        line += s[k] == '\n';
      char buf[64];
      std::snprintf(buf, sizeof(buf), "invalid character value 0x%X",
                    ctrl ? c : (s[i + 2] == '\xBE' ? 0xFFFE : 0xFFFF));
      throw MapError(std::string(kNotWellFormed) + buf, path, line);
    }
  }

  // ---- the tree (after the declaration, already checked), then its names as lxml spells them
  XmlDoc doc;
  if (data == &converted)
    data = &doc.keepText(std::move(converted));  // the views point into the text the document keeps
  doc.elems_.reserve(data->size() / 32 + 1);  // about 40 bytes of text per element and 20 per attribute in OSM
  doc.attrs_.reserve(data->size() / 16 + 1);
  PreScan scan(*data, body, path, &doc);
  scan.run();
  if (scan.needs_namespaces_)
    resolveNamespaces(&doc, path);
  const XmlElem& root = doc.root();
  if (!root.name.is("osm"))
    throw MapError("root element is <" + root.name.str() + ">, expected <osm>", path, root.line,
                   "<" + root.name.str() + ">");
  return doc;
}

}  // namespace detail
}  // namespace osmag

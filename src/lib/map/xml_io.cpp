#include "xml_io.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <set>

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tinyxml2.h>

#include "osmag_llm/map/errors.h"
#include "pycompat.h"
#include "xml_prescan.h"

namespace osmag
{
namespace detail
{

const std::string* XmlElement::get(const char* key) const
{
  for (const auto& kv : attrs)
    if (kv.first == key)
      return &kv.second;
  return nullptr;
}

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

// ---------------------------------------------------------------------------------------------- namespaces
const char* const kXmlUri = "http://www.w3.org/XML/1998/namespace";

class Converter
{
public:
  Converter(const std::vector<int>& lines, const std::string& path) : lines_(lines), path_(path) {}

  void convert(const tinyxml2::XMLElement* el, XmlElement* out)
  {
    const size_t idx = next_++;
    out->line = idx < lines_.size() ? lines_[idx] : 0;
    const size_t mark = ns_.size();
    bool prefixed_attr = false;
    for (const tinyxml2::XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
    {
      const char* n = a->Name();
      if (std::strcmp(n, "xmlns") == 0)
      {
        ns_.emplace_back(std::string(), decodeAttr(a->Value()));
      }
      else if (std::strncmp(n, "xmlns:", 6) == 0)
      {
        std::string xp, xl;
        split(n, &xp, &xl, out->line);  // "xmlns:" / "xmlns:a:b" are not QNames
        const std::string uri = decodeAttr(a->Value());
        if (uri.empty())
          throw MapError(std::string(kNotWellFormed) + n + ": Empty XML namespace is not allowed", path_, out->line);
        if (xl == "xmlns")
          throw MapError(std::string(kNotWellFormed) + "redefinition of the xmlns prefix is forbidden", path_,
                         out->line);
        if (xl == "xml" && uri != kXmlUri)
          throw MapError(std::string(kNotWellFormed) + "xml namespace prefix mapped to wrong URI", path_, out->line);
        ns_.emplace_back(xl, uri);
      }
      else if (std::strchr(n, ':'))
      {
        prefixed_attr = true;
      }
    }
    const std::string raw = el->Name();
    std::string prefix, local;
    if (split(raw, &prefix, &local, out->line))
    {
      const std::string* uri = lookup(prefix);
      if (!uri || uri->empty())
        throw MapError(std::string(kNotWellFormed) + "Namespace prefix " + prefix + " on " + local +
                           " is not defined",
                       path_, out->line);
      out->name = "{" + *uri + "}" + local;
    }
    else
    {
      const std::string* uri = lookup("");
      out->name = uri && !uri->empty() ? "{" + *uri + "}" + local : local;
    }
    size_t n_attrs = 0;
    for (const tinyxml2::XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
      ++n_attrs;
    out->attrs.reserve(n_attrs);
    for (const tinyxml2::XMLAttribute* a = el->FirstAttribute(); a; a = a->Next())
    {
      const char* n = a->Name();
      if (std::strcmp(n, "xmlns") == 0 || std::strncmp(n, "xmlns:", 6) == 0)
        continue;
      if (!prefixed_attr || !std::strchr(n, ':'))
      {
        out->attrs.emplace_back(n, decodeAttr(a->Value()));
        continue;
      }
      std::string aprefix, alocal;
      split(n, &aprefix, &alocal, out->line);
      const std::string* uri = lookup(aprefix);
      if (!uri || uri->empty())
        throw MapError(std::string(kNotWellFormed) + "Namespace prefix " + aprefix + " for " + alocal + " on " +
                           local + " is not defined",
                       path_, out->line);
      const std::string full = "{" + *uri + "}" + alocal;
      for (const auto& kv : out->attrs)
        if (kv.first == full)
          throw MapError(std::string(kNotWellFormed) + "Namespaced Attribute " + alocal + " in '" + *uri +
                             "' redefined",
                         path_, out->line);
      out->attrs.emplace_back(full, decodeAttr(a->Value()));
    }
    size_t n_children = 0;
    for (const tinyxml2::XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement())
      ++n_children;
    out->children.reserve(n_children);  // no moves of converted subtrees while the list grows
    for (const tinyxml2::XMLElement* c = el->FirstChildElement(); c; c = c->NextSiblingElement())
    {
      out->children.emplace_back();
      convert(c, &out->children.back());
    }
    ns_.resize(mark);
  }

  size_t count() const { return next_; }

private:
  const std::string* lookup(const std::string& prefix) const
  {
    for (size_t i = ns_.size(); i-- > 0;)
      if (ns_[i].first == prefix)
        return &ns_[i].second;
    static const std::string kXml = kXmlUri;
    return prefix == "xml" ? &kXml : nullptr;
  }

  bool split(const std::string& raw, std::string* prefix, std::string* local, int line)
  {
    const size_t c = raw.find(':');
    if (c == std::string::npos)
    {
      *local = raw;
      return false;
    }
    *prefix = raw.substr(0, c);
    *local = raw.substr(c + 1);
    if (prefix->empty() || local->empty() || local->find(':') != std::string::npos)
      throw MapError(std::string(kNotWellFormed) + "Failed to parse QName '" + raw + "'", path_, line);
    return true;
  }

  const std::vector<int>& lines_;
  const std::string& path_;
  size_t next_ = 0;
  std::vector<std::pair<std::string, std::string>> ns_;
};

}  // namespace

XmlElement parseXml(const std::string& input, const std::string& path)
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
                             path, 1);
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
    for (size_t i = 0; i < s.size(); ++i)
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
  for (size_t i = 0; i < s.size(); ++i)
  {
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

  // ---- lexical pre-scan (after the declaration, already checked)
  PreScan scan(s, body, path);
  scan.run();

  // ---- tree
  tinyxml2::XMLDocument doc(true, tinyxml2::PRESERVE_WHITESPACE);
  if (doc.Parse(scan.out_.data(), scan.out_.size()) != tinyxml2::XML_SUCCESS)
  {
    // the rewritten text keeps every line break of the input: tinyxml2's line is the input's
    throw MapError(std::string(kNotWellFormed) + (doc.ErrorStr() ? doc.ErrorStr() : doc.ErrorName()), path,
                   doc.ErrorLineNum());
  }
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (!root || root->NextSiblingElement())
    throw MapError(std::string(kNotWellFormed) + "expected exactly one root element", path,
                   scan.start_lines_.empty() ? 0 : scan.start_lines_.front());
  XmlElement out;
  Converter conv(scan.start_lines_, path);
  conv.convert(root, &out);
  if (conv.count() != scan.start_lines_.size())
    throw MapError(std::string(kNotWellFormed) + "element structure not understood (" +
                       std::to_string(conv.count()) + " elements parsed, " +
                       std::to_string(scan.start_lines_.size()) + " start tags seen)",
                   path, 0);
  if (out.name != "osm")
    throw MapError("root element is <" + out.name + ">, expected <osm>", path, out.line, "<" + out.name + ">");
  return out;
}

}  // namespace detail
}  // namespace osmag

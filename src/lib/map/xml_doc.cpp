// The flat XML document's arena (class XmlDoc, xml_doc.h).
#include "xml_doc.h"

#include <utility>

namespace osmag
{
namespace detail
{

StrRef XmlDoc::store(const char* s, size_t n)
{
  if (n == 0)
    return StrRef("", 0);
  if (chunks_.empty() || chunk_size_ - chunk_used_ < n)
  {
    // chunks are never reallocated: earlier views stay valid
    const size_t size = n > 65536 ? n : 65536;
    chunks_.emplace_back(new char[size]);
    chunk_size_ = size;
    chunk_used_ = 0;
  }
  char* p = chunks_.back().get() + chunk_used_;
  std::memcpy(p, s, n);
  chunk_used_ += n;
  return StrRef(p, n);
}

const std::string& XmlDoc::keepText(std::string text)
{
  text_.reset(new std::string(std::move(text)));
  return *text_;
}

}  // namespace detail
}  // namespace osmag

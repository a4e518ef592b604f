// Private to src/lib/map (not installed): an index from element ids to indices, for the builder's hot lookups (every
// <nd ref> of a 50,000-room map: 360,000 of them); a std::unordered_map<std::string, int> costs a node allocation
// per key and several cache misses per lookup.  Ids written as canonical decimal integers ("-164221", "42": no '+',
// no leading zero, no "-0"; one text per integer) that lie in a range not much wider than their number (JOSM's
// negative ids, the osmAG tools') go to a plain array indexed by the integer; every other id to a flat
// open-addressing hash table whose keys are views (StrRef) that must outlive the index (the parsed document's).  The
// hash is seeded per index, so that a map's ids cannot be chosen to collide on every run; results never depend on
// it (only the order of probes does).
#ifndef OSMAG_LLM_MAP_ID_INDEX_H
#define OSMAG_LLM_MAP_ID_INDEX_H

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "xml_doc.h"

namespace osmag
{
namespace detail
{

class IdIndex
{
public:
  /// An empty index shaped for `keys`, the keys that are to be inserted (in any order, duplicates allowed).
  explicit IdIndex(const std::vector<StrRef>& keys) : seed_(reinterpret_cast<uintptr_t>(this) * 0x9E3779B97F4A7C15ULL)
  {
    size_t n_int = 0;
    int64_t lo = 0, hi = 0;
    for (const StrRef& k : keys)
    {
      int64_t v;
      if (!canonicalInt(k, &v))
        continue;
      lo = n_int == 0 || v < lo ? v : lo;
      hi = n_int == 0 || v > hi ? v : hi;
      ++n_int;
    }
    // dense: at most 4 array entries per integer key (and the span fits in a size_t)
    if (n_int > 0 && static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo) < 4 * static_cast<uint64_t>(n_int) + 1024)
    {
      dense_lo_ = lo;
      dense_.assign(static_cast<size_t>(static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo)) + 1, -1);
    }
    size_t cap = 16;
    while (cap < 2 * (keys.size() - (dense_.empty() ? 0 : n_int)))
      cap *= 2;
    slots_.assign(cap, Slot());
  }

  /// The index stored for `key`, or -1.
  int find(const StrRef& key) const
  {
    int64_t v;
    if (!dense_.empty() && canonicalInt(key, &v) && v >= dense_lo_ &&
        static_cast<uint64_t>(v - dense_lo_) < dense_.size())
      return dense_[static_cast<size_t>(v - dense_lo_)];
    const uint64_t h = hash(key);
    for (size_t i = h & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1))
    {
      const Slot& s = slots_[i];
      if (s.idx < 0)
        return -1;
      if (s.hash == static_cast<uint32_t>(h >> 32) && key.equals(s.key, s.len))
        return s.idx;
    }
  }

  /// Stores key -> idx unless the key is there; returns the index already stored, or -1 when it was added.
  int insert(const StrRef& key, int idx)
  {
    int64_t v;
    if (!dense_.empty() && canonicalInt(key, &v) && v >= dense_lo_ &&
        static_cast<uint64_t>(v - dense_lo_) < dense_.size())
    {
      int& e = dense_[static_cast<size_t>(v - dense_lo_)];
      if (e >= 0)
        return e;
      e = idx;
      return -1;
    }
    // any other key (one outside the array's range too: find() looks for those here)
    if (2 * (size_ + 1) > slots_.size())
      grow();
    const uint64_t h = hash(key);
    for (size_t i = h & (slots_.size() - 1);; i = (i + 1) & (slots_.size() - 1))
    {
      Slot& s = slots_[i];
      if (s.idx < 0)
      {
        s = Slot{ key.data, static_cast<uint32_t>(key.size), static_cast<uint32_t>(h >> 32), idx };
        ++size_;
        return -1;
      }
      if (s.hash == static_cast<uint32_t>(h >> 32) && key.equals(s.key, s.len))
        return s.idx;
    }
  }

private:
  struct Slot
  {
    const char* key = nullptr;
    uint32_t len = 0;
    uint32_t hash = 0;
    int idx = -1;  ///< -1: empty
  };

  /// The key as a canonical decimal integer (one text per value, |v| < 10^18).
  static bool canonicalInt(const StrRef& k, int64_t* out)
  {
    size_t i = k.size > 0 && k.data[0] == '-' ? 1 : 0;
    const size_t nd = k.size - i;
    if (nd == 0 || nd > 18 || (k.data[i] == '0' && (nd > 1 || i == 1)))
      return false;
    int64_t v = 0;
    for (; i < k.size; ++i)
    {
      const char c = k.data[i];
      if (c < '0' || c > '9')
        return false;
      v = v * 10 + (c - '0');
    }
    *out = k.data[0] == '-' ? -v : v;
    return true;
  }

  uint64_t hash(const StrRef& key) const
  {
    // 8 bytes at a time, multiply and xor-shift (murmur-like); ids are short
    uint64_t h = seed_ ^ (key.size * 0xC6A4A7935BD1E995ULL);
    size_t i = 0;
    for (; i + 8 <= key.size; i += 8)
    {
      uint64_t w;
      std::memcpy(&w, key.data + i, 8);
      h = (h ^ mix(w)) * 0xC6A4A7935BD1E995ULL;
    }
    if (i < key.size)
    {
      uint64_t w = 0;
      std::memcpy(&w, key.data + i, key.size - i);
      h = (h ^ mix(w)) * 0xC6A4A7935BD1E995ULL;
    }
    return mix(h);
  }

  static uint64_t mix(uint64_t v)
  {
    v ^= v >> 33;
    v *= 0xFF51AFD7ED558CCDULL;
    v ^= v >> 33;
    v *= 0xC4CEB9FE1A85EC53ULL;
    v ^= v >> 33;
    return v;
  }

  void grow()
  {
    std::vector<Slot> old;
    old.swap(slots_);
    slots_.assign(old.size() * 2, Slot());
    size_ = 0;
    for (const Slot& s : old)
      if (s.idx >= 0)
        insert(StrRef(s.key, s.len), s.idx);
  }

  uint64_t seed_;
  int64_t dense_lo_ = 0;
  std::vector<int> dense_;  ///< canonical integer keys: dense_[v - dense_lo_], -1 when absent (empty: not used)
  std::vector<Slot> slots_;
  size_t size_ = 0;
};

}  // namespace detail
}  // namespace osmag

#endif  // OSMAG_LLM_MAP_ID_INDEX_H

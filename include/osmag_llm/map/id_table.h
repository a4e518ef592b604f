// An index from element ids to their positions in the vector that holds the elements: osmag::Map's lookups by id
// (nodes, areas, passages).  Open addressing over (position, hash) pairs only: the ids are read from the elements
// themselves, so the table is small, is copied with the Map, and needs no allocation per id (a 50,000-room map has
// 200,000 nodes).
#ifndef OSMAG_LLM_MAP_ID_TABLE_H
#define OSMAG_LLM_MAP_ID_TABLE_H

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace osmag
{

class IdTable
{
public:
  /// Room for n ids without growing.
  void reserve(size_t n)
  {
    size_t cap = 16;
    while (cap < 2 * n)
      cap *= 2;
    if (cap > slots_.size())
      rehash(cap);
  }

  /// The position stored for `id`, or -1.  idOf(position) gives the id of the element at a position.
  template <class IdOf>
  int find(const std::string& id, const IdOf& idOf) const
  {
    if (slots_.empty())
      return -1;
    const uint32_t h = hash(id);
    const size_t mask = slots_.size() - 1;
    for (size_t i = h & mask; slots_[i].pos >= 0; i = (i + 1) & mask)
      if (slots_[i].hash == h && idOf(slots_[i].pos) == id)
        return slots_[i].pos;
    return -1;
  }

  /// Stores id -> pos unless the id is there (idOf as for find); returns false when it was there.
  template <class IdOf>
  bool insert(const std::string& id, int pos, const IdOf& idOf)
  {
    if (2 * (size_ + 1) > slots_.size())
      rehash(slots_.empty() ? 16 : 2 * slots_.size());
    const uint32_t h = hash(id);
    const size_t mask = slots_.size() - 1;
    size_t i = h & mask;
    for (; slots_[i].pos >= 0; i = (i + 1) & mask)
      if (slots_[i].hash == h && idOf(slots_[i].pos) == id)
        return false;
    slots_[i] = Slot{ pos, h };
    ++size_;
    return true;
  }

  size_t size() const { return size_; }

private:
  struct Slot
  {
    int pos = -1;  ///< -1: empty
    uint32_t hash = 0;
  };

  static uint32_t hash(const std::string& id)
  {
    const uint64_t h = std::hash<std::string>()(id);
    return static_cast<uint32_t>(h ^ (h >> 32));
  }

  void rehash(size_t cap)
  {
    std::vector<Slot> old(cap);
    old.swap(slots_);
    const size_t mask = cap - 1;
    for (const Slot& s : old)
    {
      if (s.pos < 0)
        continue;
      size_t i = s.hash & mask;
      while (slots_[i].pos >= 0)
        i = (i + 1) & mask;
      slots_[i] = s;
    }
  }

  std::vector<Slot> slots_;  ///< a power of two long, at most half full
  size_t size_ = 0;
};

}  // namespace osmag

#endif  // OSMAG_LLM_MAP_ID_TABLE_H

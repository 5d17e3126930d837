#pragma once
// StringIndex<T>: string -> T* lookup for a hot path, by string_view and without building a
// std::string. Open addressing with linear probing in one flat array of {hash, key, value}, so a
// lookup touches one slot (plus the key it compares) instead of a hash map's bucket and node
// chain: with thousands of sessions those are cache misses on every frame. Keys are not owned:
// each entry points at a std::string that must outlive the index (the session's own name).
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace aspace::stream {

template <class T>
class StringIndex {
 public:
  /// nullptr when `key` was never inserted.
  T* find(std::string_view key) const {
    if (slots_.empty()) return nullptr;
    const std::uint64_t h = hashOf(key);
    for (std::size_t i = h & mask_;; i = (i + 1) & mask_) {
      const Slot& s = slots_[i];
      if (!s.value) return nullptr;
      if (s.hash == h && *s.key == key) return s.value;
    }
  }
  /// Adds (or replaces) `*key` -> `value`; `key` must stay valid and unchanged while indexed.
  void insert(const std::string* key, T* value) {
    if ((size_ + 1) * 2 > slots_.size()) grow();  // at most half full: short probes
    if (place(slots_, mask_, {hashOf(*key), key, value})) ++size_;
  }
  std::size_t size() const { return size_; }

 private:
  struct Slot {
    std::uint64_t hash = 0;
    const std::string* key = nullptr;
    T* value = nullptr;
  };
  static std::uint64_t hashOf(std::string_view key) { return std::hash<std::string_view>{}(key); }
  /// True when a new key was placed (false: an existing key's value replaced).
  static bool place(std::vector<Slot>& slots, std::size_t mask, const Slot& entry) {
    for (std::size_t i = entry.hash & mask;; i = (i + 1) & mask) {
      Slot& s = slots[i];
      if (!s.value) {
        s = entry;
        return true;
      }
      if (s.hash == entry.hash && *s.key == *entry.key) {
        s = entry;
        return false;
      }
    }
  }
  void grow() {
    std::vector<Slot> bigger(slots_.empty() ? 64 : slots_.size() * 2);
    const std::size_t mask = bigger.size() - 1;
    for (const Slot& s : slots_)
      if (s.value) place(bigger, mask, s);
    slots_.swap(bigger);
    mask_ = mask;
  }
  std::vector<Slot> slots_;
  std::size_t mask_ = 0;
  std::size_t size_ = 0;
};

}  // namespace aspace::stream

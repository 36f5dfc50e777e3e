#pragma once
// A stage's switched-on effects: a set over an enum class with a ChoiceTable
// (core/choice.hpp), read with ConfigNode::effect_list<E>() (core/config.hpp). It
// iterates, and names its effects, in table order; the table is the only place an
// effect's spelling lives:
//
//   enum class DriftEffect { galactic_heating, gas_drag, alfven_wing };
//   EffectSet<DriftEffect> on{DriftEffect::gas_drag};
//   if (on.has(DriftEffect::gas_drag)) ...
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <iterator>
#include <string>
#include <vector>

#include "core/choice.hpp"

namespace tidalfrag {

template <class E>
class EffectSet {
  static constexpr std::size_t kCount = std::size(ChoiceTable<E>::entries);
  static_assert(kCount <= 64, "EffectSet: at most 64 effects in a ChoiceTable");

 public:
  EffectSet() = default;
  EffectSet(std::initializer_list<E> values) {
    for (const E value : values) add(value);
  }
  // Every effect of the table.
  static EffectSet all() {
    EffectSet s;
    for (const auto& entry : ChoiceTable<E>::entries) s.add(entry.first);
    return s;
  }
  // The effects named `names`; std::invalid_argument (choice_from_name) for an unknown one.
  static EffectSet from_names(const std::vector<std::string>& names) {
    EffectSet s;
    for (const auto& name : names) s.add(choice_from_name<E>(name));
    return s;
  }

  bool has(E value) const { return (bits_ & bit(value)) != 0; }
  void add(E value) { bits_ |= bit(value); }
  void remove(E value) { bits_ &= ~bit(value); }
  bool empty() const { return bits_ == 0; }
  std::size_t size() const {
    std::size_t n = 0;
    for (std::uint64_t b = bits_; b; b &= b - 1) ++n;
    return n;
  }
  // True when every effect of `other` is in this set.
  bool contains(const EffectSet& other) const { return (other.bits_ & ~bits_) == 0; }
  // The effects of both sets.
  EffectSet operator&(const EffectSet& other) const { return from_bits(bits_ & other.bits_); }
  EffectSet operator|(const EffectSet& other) const { return from_bits(bits_ | other.bits_); }
  bool operator==(const EffectSet& other) const { return bits_ == other.bits_; }
  bool operator!=(const EffectSet& other) const { return bits_ != other.bits_; }

  // The effects, in table order.
  std::vector<E> values() const {
    std::vector<E> out;
    for (const auto& entry : ChoiceTable<E>::entries)
      if (has(entry.first)) out.push_back(entry.first);
    return out;
  }
  // Their names, in table order.
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& entry : ChoiceTable<E>::entries)
      if (has(entry.first)) out.emplace_back(entry.second);
    return out;
  }
  // "a,b,c" (empty for none), in table order.
  std::string joined(const char* separator = ",") const {
    std::string out;
    for (const auto& name : names()) out += (out.empty() ? "" : separator) + name;
    return out;
  }

  // Iteration in table order.
  class const_iterator {
   public:
    using iterator_category = std::forward_iterator_tag;
    using value_type = E;
    using difference_type = std::ptrdiff_t;
    using pointer = const E*;
    using reference = E;
    const_iterator(std::uint64_t bits, std::size_t pos) : bits_(bits), pos_(pos) { skip(); }
    E operator*() const { return ChoiceTable<E>::entries[pos_].first; }
    const_iterator& operator++() {
      ++pos_;
      skip();
      return *this;
    }
    const_iterator operator++(int) {
      const_iterator before = *this;
      ++*this;
      return before;
    }
    bool operator==(const const_iterator& other) const { return pos_ == other.pos_; }
    bool operator!=(const const_iterator& other) const { return pos_ != other.pos_; }

   private:
    void skip() {
      while (pos_ < kCount && !(bits_ & (std::uint64_t{1} << pos_))) ++pos_;
    }
    std::uint64_t bits_;
    std::size_t pos_;
  };
  const_iterator begin() const { return {bits_, 0}; }
  const_iterator end() const { return {bits_, kCount}; }

 private:
  // One bit per table position (an enum value outside the table has none).
  static std::uint64_t bit(E value) {
    for (std::size_t i = 0; i < kCount; ++i)
      if (ChoiceTable<E>::entries[i].first == value) return std::uint64_t{1} << i;
    return 0;
  }
  static EffectSet from_bits(std::uint64_t bits) {
    EffectSet s;
    s.bits_ = bits;
    return s;
  }
  std::uint64_t bits_ = 0;
};

}  // namespace tidalfrag

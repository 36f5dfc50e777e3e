#pragma once
// Compile-time lists of contact pieces and what the contact engine derives from them:
// the pieces' order, their history columns and per-pair constants laid end to end, and
// a loop over the pieces that a kernel instance has switched on. No piece is named here
// (the lists are in dem/engine/contact/pieces.hpp).
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>

namespace tidalfrag::dem::contact {

template <class... P>
struct PieceList {};

// The normal laws (one of them active) followed by the optional pieces (each on or off),
// as one sequence: piece i of the sequence is law i for i < law_count, else optional
// piece i - law_count. Mask bit b switches optional piece b on.
template <class Laws, class Optional>
struct PieceRegistry;

template <class... L, class... O>
struct PieceRegistry<PieceList<L...>, PieceList<O...>> {
  using Model = std::tuple<L..., O...>;
  template <std::size_t I>
  using Piece = std::tuple_element_t<I, Model>;
  static constexpr std::size_t law_count = sizeof...(L);
  static constexpr std::size_t optional_count = sizeof...(O);
  static constexpr std::size_t count = law_count + optional_count;
  static constexpr unsigned mask_count = 1u << optional_count;

  static constexpr int widths[count] = {L::history_width..., O::history_width...};
  static constexpr int constant_counts[count] = {L::constant_count..., O::constant_count...};
  static constexpr bool reduced_radius_users[count] = {L::needs_reduced_radius..., O::needs_reduced_radius...};

  // Total history columns and per-pair constants over every piece.
  static constexpr int history_width = (0 + ... + L::history_width) + (0 + ... + O::history_width);
  static constexpr int constant_width = (0 + ... + L::constant_count) + (0 + ... + O::constant_count);

  // Where piece i's history columns and constants start.
  static constexpr int history_offset(std::size_t i) {
    int s = 0;
    for (std::size_t k = 0; k < i; ++k) s += widths[k];
    return s;
  }
  static constexpr int constant_offset(std::size_t i) {
    int s = 0;
    for (std::size_t k = 0; k < i; ++k) s += constant_counts[k];
    return s;
  }
  // Whether piece i is on with normal law `law` and optional pieces `mask`.
  static constexpr bool active(std::size_t i, std::size_t law, unsigned mask) {
    return i < law_count ? i == law : ((mask >> (i - law_count)) & 1u) != 0;
  }
  static constexpr bool needs_reduced_radius(std::size_t law, unsigned mask) {
    for (std::size_t i = 0; i < count; ++i)
      if (active(i, law, mask) && reduced_radius_users[i]) return true;
    return false;
  }
  // The sequence index of piece T.
  template <class T>
  static constexpr std::size_t index_of() {
    constexpr bool same[count] = {std::is_same_v<T, L>..., std::is_same_v<T, O>...};
    for (std::size_t i = 0; i < count; ++i)
      if (same[i]) return i;
    return count;
  }

  // f(std::integral_constant<std::size_t, i>) for every piece i, in sequence order.
  template <class F>
  static void for_each(F&& f) {
    for_each_impl(f, std::make_index_sequence<count>{});
  }
  // The same for the pieces on with (law, mask), known at run time (set-up, diagnostics).
  template <class F>
  static void for_each_on(std::size_t law, unsigned mask, F&& f) {
    for_each([&](auto i) {
      if (active(decltype(i)::value, law, mask)) f(i);
    });
  }
  // The same for the pieces on in the instance (Law, Mask), resolved at compile time.
  template <std::size_t Law, unsigned Mask, class F>
  static void for_each_active(F&& f) {
    for_each([&](auto i) {
      if constexpr (active(decltype(i)::value, Law, Mask)) f(i);
    });
  }

 private:
  template <class F, std::size_t... I>
  static void for_each_impl(F& f, std::index_sequence<I...>) {
    (f(std::integral_constant<std::size_t, I>{}), ...);
  }
};

}  // namespace tidalfrag::dem::contact

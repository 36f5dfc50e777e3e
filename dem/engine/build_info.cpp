#include "dem/engine/build_info.hpp"

namespace tidalfrag::dem {

std::string build_instruction_set() {
  std::string s;
#ifdef TIDALFRAG_NATIVE_BUILD
  s = "-march=native:";
#else
  s = "portable build:";
#endif
#if defined(__AVX512F__)
  s += " AVX-512F";
#endif
#if defined(__AVX2__)
  s += " AVX2";
#elif defined(__AVX__)
  s += " AVX";
#endif
#if defined(__FMA__)
  s += " FMA";
#endif
#if defined(__SSE4_2__)
  s += " SSE4.2";
#elif defined(__SSE2__)
  s += " SSE2";
#endif
#if defined(__ARM_NEON)
  s += " NEON";
#endif
  return s;
}

}  // namespace tidalfrag::dem

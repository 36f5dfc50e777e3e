#pragma once
// What the DEM library was compiled for: the vector instruction set the compiler could
// use (TIDALFRAG_NATIVE=ON builds for the host's, -march=native; the default is the
// portable x86-64 baseline, SSE2), for benchmark output.
#include <string>

namespace tidalfrag::dem {

// E.g. "portable build: SSE2" or "-march=native: AVX-512F AVX2 FMA".
std::string build_instruction_set();

}  // namespace tidalfrag::dem

#include "core/hash.hpp"

#include <cstdint>
#include <cstdio>

namespace tidalfrag {

std::string content_hash(const std::string& bytes) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a offset basis
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;  // FNV prime
  }
  char out[17];
  std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h));
  return out;
}

}  // namespace tidalfrag

#pragma once
// Stable content hashes for the artifact cache (not cryptographic).
#include <string>

namespace tidalfrag {

// 64-bit FNV-1a of the bytes, as 16 hex digits.
std::string content_hash(const std::string& bytes);

}  // namespace tidalfrag

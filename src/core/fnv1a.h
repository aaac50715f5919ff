// FNV-1a, 64 bit: a change detector (of a resolved scenario, of the files of a model), not a
// cryptographic hash. Header-only.
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace wmr {

class Fnv1a64 {
 public:
  Fnv1a64& Add(const std::string& bytes) {
    for (unsigned char c : bytes) h_ = (h_ ^ c) * 0x100000001b3ull;
    return *this;
  }
  // 16 lowercase hex digits
  std::string Hex() const {
    char buf[17];
    std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h_));
    return buf;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ull;
};

}  // namespace wmr

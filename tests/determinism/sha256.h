#pragma once
// SHA-256 (FIPS 180-4) of a byte string, as lowercase hex: what `sha256sum` prints.
#include <string>

namespace articover::testing {

std::string Sha256Hex(const std::string& bytes);

}  // namespace articover::testing

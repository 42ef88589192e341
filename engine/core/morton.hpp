// SPDX-License-Identifier: MIT
/// \file
/// \brief 2-D Morton (Z-order) codes: bit interleaving of two 32-bit cell coordinates.
///
/// code = ... y1 x1 y0 x0 (bit 0 of x is bit 0 of the code). Cells close in space get close
/// codes, so sorting particles by the Morton code of their cell keeps neighbours close in memory.
#pragma once

#include <cstdint>

namespace wcmps::morton {

/// Spread the 32 bits of v to the even bits of a 64-bit word.
constexpr std::uint64_t spread_bits(std::uint32_t v) {
    std::uint64_t x = v;
    x = (x | (x << 16)) & 0x0000FFFF0000FFFFull;
    x = (x | (x << 8)) & 0x00FF00FF00FF00FFull;
    x = (x | (x << 4)) & 0x0F0F0F0F0F0F0F0Full;
    x = (x | (x << 2)) & 0x3333333333333333ull;
    x = (x | (x << 1)) & 0x5555555555555555ull;
    return x;
}

/// Inverse of spread_bits: gather the even bits of x.
constexpr std::uint32_t compact_bits(std::uint64_t x) {
    x &= 0x5555555555555555ull;
    x = (x | (x >> 1)) & 0x3333333333333333ull;
    x = (x | (x >> 2)) & 0x0F0F0F0F0F0F0F0Full;
    x = (x | (x >> 4)) & 0x00FF00FF00FF00FFull;
    x = (x | (x >> 8)) & 0x0000FFFF0000FFFFull;
    x = (x | (x >> 16)) & 0x00000000FFFFFFFFull;
    return static_cast<std::uint32_t>(x);
}

constexpr std::uint64_t encode(std::uint32_t ix, std::uint32_t iy) {
    return spread_bits(ix) | (spread_bits(iy) << 1);
}

constexpr std::uint32_t decode_x(std::uint64_t code) {
    return compact_bits(code);
}
constexpr std::uint32_t decode_y(std::uint64_t code) {
    return compact_bits(code >> 1);
}

}  // namespace wcmps::morton

// SPDX-License-Identifier: MIT
#include "engine/core/morton.hpp"

#include <gtest/gtest.h>

namespace wcmps::morton {

// Literal bit patterns: x bits go to even positions, y bits to odd positions.
TEST(Morton, EncodeMatchesLiteralBitPatterns) {
    EXPECT_EQ(encode(0, 0), 0b0u);
    EXPECT_EQ(encode(1, 0), 0b01u);
    EXPECT_EQ(encode(0, 1), 0b10u);
    EXPECT_EQ(encode(1, 1), 0b11u);
    EXPECT_EQ(encode(2, 0), 0b0100u);
    EXPECT_EQ(encode(0, 2), 0b1000u);
    EXPECT_EQ(encode(3, 5), 0b100111u);  // x = 011, y = 101 -> y2 x2 y1 x1 y0 x0 = 1 0 0 1 1 1
    EXPECT_EQ(encode(0xFFFF, 0), 0x55555555ull);
    EXPECT_EQ(encode(0, 0xFFFF), 0xAAAAAAAAull);
    EXPECT_EQ(encode(0xFFFFFFFFu, 0xFFFFFFFFu), 0xFFFFFFFFFFFFFFFFull);
    EXPECT_EQ(encode(0x80000000u, 0), 0x4000000000000000ull);
    EXPECT_EQ(encode(0, 0x80000000u), 0x8000000000000000ull);
}

TEST(Morton, DecodeInvertsEncode) {
    for (std::uint32_t x : {0u, 1u, 7u, 1234u, 65535u, 0xDEADBEEFu})
        for (std::uint32_t y : {0u, 3u, 99u, 4096u, 0x12345678u}) {
            const auto c = encode(x, y);
            EXPECT_EQ(decode_x(c), x);
            EXPECT_EQ(decode_y(c), y);
        }
}

TEST(Morton, ZOrderOfA4x4Block) {
    // The 4 x 4 block is traversed as four 2 x 2 Z's.
    const std::uint64_t expected[4][4] = {
        {0, 1, 4, 5}, {2, 3, 6, 7}, {8, 9, 12, 13}, {10, 11, 14, 15}};
    for (std::uint32_t y = 0; y < 4; ++y)
        for (std::uint32_t x = 0; x < 4; ++x)
            EXPECT_EQ(encode(x, y), expected[y][x]);
}

static_assert(encode(3, 5) == 39, "encode is constexpr");

}  // namespace wcmps::morton

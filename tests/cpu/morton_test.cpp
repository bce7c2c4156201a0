#include <gtest/gtest.h>

#include <random>

#include "octaray/morton.hpp"

namespace octaray {
namespace {

std::uint64_t naive_morton(std::uint32_t x, std::uint32_t y, std::uint32_t z) {
  std::uint64_t code = 0;
  for (int bit = 0; bit < 21; ++bit) {
    code |= std::uint64_t{(x >> bit) & 1u} << (3 * bit);
    code |= std::uint64_t{(y >> bit) & 1u} << (3 * bit + 1);
    code |= std::uint64_t{(z >> bit) & 1u} << (3 * bit + 2);
  }
  return code;
}

TEST(Morton, EncodeMatchesBitLoopAndDecodes) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::uint32_t> coord(0, (1u << 21) - 1);
  for (int i = 0; i < 100000; ++i) {
    std::uint32_t x = coord(rng), y = coord(rng), z = coord(rng);
    std::uint64_t code = morton_encode(x, y, z);
    ASSERT_EQ(code, naive_morton(x, y, z)) << x << "," << y << "," << z;
    ASSERT_EQ(morton_decode(code), glm::uvec3(x, y, z));
  }
  EXPECT_EQ(morton_encode((1u << 21) - 1, (1u << 21) - 1, (1u << 21) - 1), (1ull << 63) - 1);
}

}  // namespace
}  // namespace octaray

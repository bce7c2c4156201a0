#include <gtest/gtest.h>

#include <random>
#include <glm/geometric.hpp>

#include "octaray/payload.hpp"

namespace octaray {
namespace {

TEST(Payload, NormalsRoundTripWithinQuantisation) {
  std::mt19937 rng(3);
  std::normal_distribution<float> g;
  for (int i = 0; i < 20000; ++i) {
    glm::vec3 n = glm::normalize(glm::vec3(g(rng), g(rng), g(rng)));
    std::uint32_t code = encode_normal(n);
    ASSERT_NE(code, 0u);
    EXPECT_GT(glm::dot(decode_normal(code), n), 0.999f) << n.x << "," << n.y << "," << n.z;
  }
}

TEST(Payload, SolidPayloadsAreNeverEmpty) {
  EXPECT_NE(make_payload({0, 0, 0}, {0, 0, -1}), k_empty);
  EXPECT_NE(make_interior_payload({0, 0, 0}), k_empty);
  EXPECT_FALSE(payload_has_normal(make_interior_payload({1, 0, 0})));
  Payload p = make_payload({1.0f, 0.5f, 0.0f}, {0, 1, 0});
  EXPECT_TRUE(payload_has_normal(p));
  EXPECT_NEAR(payload_color(p).x, 1.0f, 1e-6f);
  EXPECT_NEAR(payload_color(p).y, 0.5f, 0.01f);
  EXPECT_GT(payload_normal(p).y, 0.999f);
}

TEST(Payload, AverageOfEqualPayloadsIsThatPayload) {
  Payload p = make_payload({0.2f, 0.4f, 0.6f}, {0, 0, 1});
  Payload ps[8] = {p, p, p, p, p, p, p, p};
  EXPECT_EQ(payload_color(average_payloads(ps, 8)), payload_color(p));
  EXPECT_GT(payload_normal(average_payloads(ps, 8)).z, 0.999f);
  Payload interior[2] = {make_interior_payload({1, 1, 1}), make_interior_payload({0, 0, 0})};
  EXPECT_FALSE(payload_has_normal(average_payloads(interior, 2)));
  EXPECT_EQ(average_payloads(ps, 0), 0u);  // nothing to average: empty, not a division by zero
}

}  // namespace
}  // namespace octaray

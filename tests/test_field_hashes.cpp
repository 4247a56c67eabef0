// The default solver's fields, bit for bit: a 64-bit FNV-1a hash of ln q on every shared map at
// eps 0 and 1 (v = (1, 0)), against the table below. A change that is meant to keep the fields
// (a refactor, a faster kernel, threads) keeps this test green; one that changes them on
// purpose updates the table, and says in its commit which maps changed and why.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <map>
#include <string>

#include "hbvp/problem.hpp"
#include "hbvp/solver.hpp"
#include "shared_maps.hpp"

namespace hbvp {
namespace {

std::uint64_t fnv1a(const std::vector<double>& values) {
  std::uint64_t h = 14695981039346656037ull;
  for (const double v : values) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (const unsigned char b : bytes) h = (h ^ b) * 1099511628211ull;
  }
  return h;
}

// {map, eps}: hash of the default field.
const std::map<std::pair<std::string, int>, std::uint64_t>& expected() {
  static const std::map<std::pair<std::string, int>, std::uint64_t> table = {
      {{"arena2", 0}, 0x2757a9dbdab60087ull},
      {{"arena2", 1}, 0xac1e8b641bcc6450ull},
      {{"AR0500SR", 0}, 0x566bf8842d465c8full},
      {{"AR0500SR", 1}, 0xbe2497de84bb38e2ull},
      {{"maze512-1-0", 0}, 0x1f44563113091b3full},
      {{"maze512-1-0", 1}, 0xc39f9ae3f9490448ull},
      {{"8room_000", 0}, 0xb72067cd3a5e6524ull},
      {{"8room_000", 1}, 0xd739e8a41b5f26e9ull},
      {{"random512-10-0", 0}, 0x61cb47caa29f75cull},
      {{"random512-10-0", 1}, 0x956a587ffc6920e8ull},
      {{"Berlin_0_512", 0}, 0x1414d82b7bf18dd0ull},
      {{"Berlin_0_512", 1}, 0x3d065e0005375b73ull},
      {{"Milan_1_1024", 0}, 0x4d34b0f4e436267cull},
      {{"Milan_1_1024", 1}, 0xedddc630520f6a7full},
      {{"umass", 0}, 0xee17b04656d85d83ull},
      {{"umass", 1}, 0xb913df9cb221ea44ull},
      {{"c_space", 0}, 0xe8d703313e739a0aull},
      {{"c_space", 1}, 0x6e36bc6b3ed81f9bull},
      {{"small_maze", 0}, 0x2742e8adbac27cceull},
      {{"small_maze", 1}, 0x6de829c9b63d0c33ull},
      {{"large_maze", 0}, 0xa4f260dc5bc96bfaull},
      {{"large_maze", 1}, 0x23fd16407900d6c0ull},
      {{"small_mine", 0}, 0x6680bf5c5f5a970cull},
      {{"small_mine", 1}, 0x457c14ea4f091d70ull},
      {{"large_mine", 0}, 0x504bca92f05bb237ull},
      {{"large_mine", 1}, 0x406fc64fed95e440ull},
      {{"willow_garage", 0}, 0xc78a57c23e5a73b4ull},
      {{"willow_garage", 1}, 0x48a10aefeaa14372ull},
      {{"turtlebot3_world", 0}, 0x5a6d909b7a4f064bull},
      {{"turtlebot3_world", 1}, 0x6591b1e7a31762a0ull},
      {{"nav2_warehouse", 0}, 0xf442d4ab22d8db5cull},
      {{"nav2_warehouse", 1}, 0xaec784e349a9dd6aull},
  };
  return table;
}

class FieldHash : public ::testing::TestWithParam<std::string> {};

TEST_P(FieldHash, DefaultFieldIsTheSameBits) {
  const OccupancyMap map = testing::loadSharedMap(GetParam());
  for (const int eps : {0, 1}) {
#ifdef HBVP_SANITIZED_BUILD
    if (map.cells.size() > 300000) GTEST_SKIP() << "large map: Release build only";
#endif
    ProblemOptions po;
    po.perturbation.epsilon = eps;
    const Solution s = solve(makeProblem(map, map.goals, po), SolverOptions{});
    const std::uint64_t h = fnv1a(s.field.log_q.values());
    const auto it = expected().find({GetParam(), eps});
    if (it == expected().end()) {
      ADD_FAILURE() << "no hash for " << GetParam() << " at eps " << eps << "; this build's: 0x"
                    << std::hex << h;
      continue;
    }
    EXPECT_EQ(it->second, h) << GetParam() << " at eps " << eps << ": this build's hash is 0x"
                             << std::hex << h;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, FieldHash,
                         ::testing::ValuesIn(testing::sharedMapNames({testing::MapKind::MovingAi,
                                                                      testing::MapKind::Epic,
                                                                      testing::MapKind::Ros})),
                         [](const auto& info) { return testing::testName(info.param); });

}  // namespace
}  // namespace hbvp

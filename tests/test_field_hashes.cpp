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
      {{"arena2", 0}, 0x5ffaf43519b36b98ull},
      {{"arena2", 1}, 0x815ed8471cf4e13cull},
      {{"AR0500SR", 0}, 0x6a8e01b4c339061dull},
      {{"AR0500SR", 1}, 0x2156c1c510839306ull},
      {{"maze512-1-0", 0}, 0x1f44563113091b3full},
      {{"maze512-1-0", 1}, 0xc39f9ae3f9490448ull},
      {{"8room_000", 0}, 0x6e6190ff61a0d2dfull},
      {{"8room_000", 1}, 0x20c36db5784aa86cull},
      {{"random512-10-0", 0}, 0xde46d1ed335f8fcfull},
      {{"random512-10-0", 1}, 0x449e32abc5026a37ull},
      {{"Berlin_0_512", 0}, 0x338adfe312b2e5c0ull},
      {{"Berlin_0_512", 1}, 0x7980f4208e206005ull},
      {{"Milan_1_1024", 0}, 0xf2b3f60abe66847aull},
      {{"Milan_1_1024", 1}, 0x4acf4b2767a44abaull},
      {{"umass", 0}, 0x489952c14d3858d7ull},
      {{"umass", 1}, 0x2c515575e6698377ull},
      {{"c_space", 0}, 0x7e42679e2ca5bef2ull},
      {{"c_space", 1}, 0x21dc4ea4a845e50cull},
      {{"small_maze", 0}, 0x2742e8adbac27cceull},
      {{"small_maze", 1}, 0x6de829c9b63d0c33ull},
      {{"large_maze", 0}, 0xa4f260dc5bc96bfaull},
      {{"large_maze", 1}, 0x23fd16407900d6c0ull},
      {{"small_mine", 0}, 0x4906b90ef0c60345ull},
      {{"small_mine", 1}, 0xe2414d4b22999053ull},
      {{"large_mine", 0}, 0x5374bda677bfc554ull},
      {{"large_mine", 1}, 0x5ea691c1dbf91b93ull},
      {{"willow_garage", 0}, 0x49349a70c4917fe3ull},
      {{"willow_garage", 1}, 0xa6d663949728e54full},
      {{"turtlebot3_world", 0}, 0xe59faead05aaf8b0ull},
      {{"turtlebot3_world", 1}, 0x6e7c3df4b0712496ull},
      {{"nav2_warehouse", 0}, 0x8ceea91acdce30abull},
      {{"nav2_warehouse", 1}, 0x96e888ae14e37696ull},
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

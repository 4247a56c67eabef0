#pragma once
// Test helper shared by the solver tests: the field's -inf cells are exactly the cut-off ones.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include "hbvp/field.hpp"
#include "hbvp/problem.hpp"
#include "hbvp/reachability.hpp"

namespace hbvp::testutil {

/// No NaN in the field, and ln q = -inf exactly on obstacles and on free cells cut off from
/// every goal (gtest assertions; call from a test body or a void helper).
inline void expectInfExactlyAtCutCells(const Problem& pb, const Field& f) {
  const Grid<std::uint8_t> reach = reachableFromGoals(pb);
  for (std::size_t i = 0; i < pb.nodes.size(); ++i) {
    const double l = f.log_q.values()[i];
    ASSERT_FALSE(std::isnan(l)) << "cell " << i;
    const bool cut = pb.nodes.values()[i] == Node::Obstacle || !reach.values()[i];
    ASSERT_EQ(std::isinf(l), cut) << "cell " << i;
  }
}

}  // namespace hbvp::testutil

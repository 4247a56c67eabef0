// Standard line-of-sight shortcut smoothing of a grid path: from the current anchor, keep
// extending while the straight segment to the next path cell passes the conservative
// supercover test; emit the last visible cell as the next anchor.
#include <vector>

#include "hbvp/search.hpp"
#include "search/supercover.hpp"

namespace hbvp {

std::vector<GridPoint> smoothLineOfSight(const Problem& problem, std::span<const Cell> path) {
  std::vector<GridPoint> out;
  if (path.empty()) return out;
  out.push_back(centre(path[0]));
  std::size_t anchor = 0;
  std::size_t i = 1;
  while (i < path.size()) {
    // Invariant: anchor -> path[i-1] is visible (adjacent cells, or checked before).
    if (detail::segmentFree(problem, centre(path[anchor]), centre(path[i]))) {
      ++i;
      continue;
    }
    if (i - 1 == anchor) {
      // The raw path step itself fails the test (only possible for an invalid input path):
      // keep it verbatim rather than loop.
      out.push_back(centre(path[i]));
      anchor = i;
      ++i;
      continue;
    }
    anchor = i - 1;
    out.push_back(centre(path[anchor]));
  }
  if (anchor != path.size() - 1) out.push_back(centre(path.back()));
  return out;
}

}  // namespace hbvp

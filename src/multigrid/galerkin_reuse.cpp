// The Galerkin levels the q-space FMG keeps between solves (fmg.hpp, FmgScratch): rebuilt in
// place, or updated around the cells that changed.
#include "multigrid/fmg.hpp"

#include <algorithm>
#include <cstring>

namespace hbvp::detail {
namespace {

// Where few cells changed between the problem `old` was built for and `pb`: the box of the
// fine operator's rows that differ (padded coordinates: the changed nodes and their
// neighbours), empty when none does. Nothing when the coarse levels must be rebuilt: another
// size or stencil, a per-cell direction field, or a box over a quarter of the map (a local
// update then costs about as much as a rebuild).
std::optional<CoarseBox> changedRows(const QLevel& old, const Problem& pb, const Gauge* gauge) {
  // A uniform fine operator is its stencil (gauged or not) and its mask: the mask is what is
  // compared below.
  if (old.w != pb.width() || old.h != pb.height() || !old.uniform || !pb.uniform() ||
      old.s != fineStencil(pb, gauge)) {
    return std::nullopt;
  }
  // Rows that match byte for byte are skipped whole (memcmp); a differing row is scanned from
  // both ends for its first and last change. The box only grows, so the scan stops as soon as
  // it passes a quarter of the map: two unrelated maps cost a quarter of a comparison.
  const double quarter = 0.25 * old.w * old.h;
  CoarseBox b{old.w + 1, old.h + 1, 0, 0};
  const auto w = static_cast<std::size_t>(old.w);
  for (int y = 0; y < old.h; ++y) {
    const Node* was = old.node.data() + old.at(1, y + 1);
    const Node* now = pb.nodes.data() + static_cast<std::size_t>(y) * w;
    if (std::memcmp(was, now, w * sizeof(Node)) == 0) continue;
    int x0 = 0, x1 = old.w - 1;
    while (was[x0] == now[x0]) ++x0;
    while (was[x1] == now[x1]) --x1;
    // Node (x, y) is padded (x + 1, y + 1); its neighbours' rows couple to it.
    b.x0 = std::min(b.x0, x0);
    b.x1 = std::max(b.x1, x1 + 2);
    b.y0 = std::min(b.y0, y);
    b.y1 = y + 2;
    if (static_cast<double>(b.x1 - b.x0 + 1) * (b.y1 - b.y0 + 1) > quarter) return std::nullopt;
  }
  if (b.x1 < b.x0) return CoarseBox{};
  return b;
}

}  // namespace

void buildGalerkinLevels(const Problem& pb, const PaperMultigridOptions& mg, FmgScratch* ws,
                         QLevel& fine, std::optional<GalerkinHierarchy>& galerkin,
                         const Gauge* gauge) {
  std::optional<CoarseBox> changed;
  if (ws != nullptr) {
    // A hierarchy fitted to the last field (GalerkinHierarchy::fitTo) is rebuilt in full.
    if (ws->galerkin && !ws->galerkin->fitted() &&
        ws->galerkin->coarsestCells() == mg.coarsest_cells) {
      changed = changedRows(ws->fine, pb, gauge);
    }
    fine = std::move(ws->fine);
    galerkin = std::move(ws->galerkin);
    ws->galerkin.reset();
  }
  makeFineLevel(pb, fine, gauge);
  // The coarse levels' own sweeps (PaperMultigridOptions::coarse_sweeps; the default solver's
  // attempt sets 0), or alpha_1 and alpha_2. Only paper-mode FMGs build these levels.
  const bool own = mg.coarse_sweeps > 0;
  const int pre = own ? mg.coarse_sweeps : mg.pre_smooth;
  const int post = own ? mg.coarse_sweeps : mg.post_smooth;
  if (changed) {
    galerkin->update(fine, *changed, pre, post);
  } else if (galerkin) {
    galerkin->rebuild(fine, mg.coarsest_cells, pre, post);
  } else {
    galerkin.emplace(fine, mg.coarsest_cells, pre, post);
  }
}

void returnGalerkinLevels(FmgScratch& ws, QLevel& fine,
                          std::optional<GalerkinHierarchy>& galerkin) {
  ws.fine = std::move(fine);
  ws.galerkin = std::move(galerkin);
}

}  // namespace hbvp::detail

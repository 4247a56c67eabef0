#pragma once
// The change file of `hbvp replan`: one edit step per line, edits within a step separated by
// ';'. An edit is `KIND X,Y [X2,Y2]`: KIND is free, obstacle, unknown or goal, and the cells
// are the inclusive rectangle from (X,Y) to (X2,Y2) (one cell when X2,Y2 is left out). '#'
// starts a comment; blank lines are ignored. Example:
//   obstacle 100,50 102,60          # close a corridor
//   free 100,50 102,60; goal 20,110  # reopen it, and add a goal
#include <filesystem>
#include <string>
#include <vector>

#include "hbvp/replan.hpp"

namespace hbvp::io {

using EditStep = std::vector<CellEdit>;

/// Errors are InputError `<file>:<line>: expected ..., found ...`. A file without any step is
/// an error too.
std::vector<EditStep> parseChanges(const std::string& text, const std::string& name);
std::vector<EditStep> readChanges(const std::filesystem::path& file);

}  // namespace hbvp::io

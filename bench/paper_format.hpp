#pragma once
// Formatting and aggregation helpers of the bench_paper reports.
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "paper_common.hpp"

namespace hbvp::bench {

inline std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

/// Milliseconds with about three significant digits.
inline std::string ms(double v) {
  if (!std::isfinite(v)) return "n/a";
  if (v >= 100.0) return fmt("%.0f", v);
  if (v >= 10.0) return fmt("%.1f", v);
  if (v >= 1.0) return fmt("%.2f", v);
  return fmt("%.3g", v);
}

/// Aggregate of one method over the environments of one size (or one shared map).
struct Cell3 {
  double median_ms = std::numeric_limits<double>::quiet_NaN();
  int runs = 0, over = 0, converged = 0, diverging = 0, errors = 0;
  std::string first_error;
  bool solver = false;  // runs carry a StopReason (not A* / Dijkstra)
  bool mostlyConverged() const { return 2 * converged > runs - errors; }
  bool overBudget() const { return runs > 0 && 2 * over > runs; }
};

inline Cell3 aggregate(const std::vector<Measurement>& all, const std::string& suite,
                       const std::string& method, int size, const std::string& map = "") {
  Cell3 c;
  std::vector<double> t;
  for (const Measurement& m : all) {
    if (m.suite != suite || m.method != method) continue;
    if (suite == "paper" ? m.size != size : m.map != map) continue;
    ++c.runs;
    if (!m.error.empty()) {
      ++c.errors;
      if (c.first_error.empty()) c.first_error = m.error;
      continue;
    }
    c.solver = c.solver || m.reason == "converged" || m.reason == "diverging" ||
               m.reason == "iteration-limit" || m.reason == "time-limit";
    c.over += m.over_budget;
    c.converged += m.reason == "converged";
    c.diverging += m.reason == "diverging";
    if (!m.skipped && std::isfinite(m.median_ms)) t.push_back(m.median_ms);
  }
  c.median_ms = median(t);
  return c;
}

/// A table cell: the median time, "> B s" past the budget, "error" when the method threw,
/// and a marker when not every run converged (solvers only).
inline std::string timeCell(const Cell3& c, double budget_s, bool solver) {
  if (c.runs == 0) return "";
  if (c.errors == c.runs) return "error";
  if (c.overBudget()) return "> " + fmt("%g", budget_s) + " s";
  std::string s = ms(c.median_ms);
  if (solver) {
    const int ok = c.converged;
    const int counted = c.runs - c.errors;
    if (ok < counted) {
      s += " (" + std::to_string(counted - ok) + "/" + std::to_string(counted) + " not conv.";
      if (c.diverging) s += ", " + std::to_string(c.diverging) + " div.";
      s += ")";
    }
  }
  return s;
}

inline std::string pct(double v) {
  return fmt(v >= 10.0 ? "%.0f" : v >= 1.0 ? "%.1f" : "%.2g", v) + "%";
}

/// ratio a/b as a percentage, "< x%" when b only has a lower bound (over budget).
inline std::string percent(const Cell3& a, const Cell3& b, double budget_s) {
  if (!std::isfinite(a.median_ms) || a.overBudget() || b.runs == 0 || b.errors == b.runs) return "";
  const std::string nc = a.solver && !a.mostlyConverged() ? " (not conv.)" : "";
  if (b.overBudget()) return "< " + pct(100.0 * a.median_ms / (budget_s * 1e3)) + nc;
  if (!std::isfinite(b.median_ms)) return "";
  return pct(100.0 * a.median_ms / b.median_ms) + nc;
}

inline std::string factor(const Cell3& a, const Cell3& b) {
  if (!std::isfinite(a.median_ms) || !std::isfinite(b.median_ms) || a.overBudget() ||
      b.median_ms <= 0)
    return "";
  const std::string nc = a.solver && !a.mostlyConverged() ? " (not conv.)" : "";
  return fmt("%.3g", a.median_ms / b.median_ms) + "x" + nc;
}

inline std::string readFirstLine(const std::string& file, const std::string& key) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) {
      const auto p = line.find(':');
      return p == std::string::npos ? line : line.substr(p + 2);
    }
  }
  return "unknown";
}

}  // namespace hbvp::bench

// Table 11.1 counted: the dispatch to the law families (op_count_<family>.cpp), the sweep
// over every law, and the report `tmtj ops` prints (docs/op-counts.md).
#include <sstream>
#include <string>
#include <vector>

#include "op_count_run.hpp"

namespace tmtj::opcount {

LawOpCount count_law_ops(CountedLaw law, int n, GainPath gains, Sizing sizing) {
  using detail::Family;
  if (n < 1 || n > kMaxCountedN) return {};
  switch (detail::family_of(law)) {
    case Family::tj: return detail::count_family<Family::tj>(law, n, gains, sizing);
    case Family::mtj: return detail::count_family<Family::mtj>(law, n, gains, sizing);
    case Family::tmtj: return detail::count_family<Family::tmtj>(law, n, gains, sizing);
    case Family::mb: return detail::count_family<Family::mb>(law, n, gains, sizing);
  }
  return {};
}

std::vector<LawOpCount> count_all_law_ops(int n_max) {
  std::vector<LawOpCount> all;
  for (CountedLaw l : kCountedLaws)
    for (Sizing s : {Sizing::fixed, Sizing::dynamic})
      for (GainPath g : {GainPath::diagonal, GainPath::full})
        for (int n = 1; n <= n_max; ++n) all.push_back(count_law_ops(l, n, g, s));
  return all;
}

namespace detail {
namespace {
std::string fmt_trans(const OpCounts& c) {
  std::string s;
  auto part = [&](std::int64_t v, const char* name) {
    if (v == 0) return;
    if (!s.empty()) s += " + ";
    s += std::to_string(v) + " " + name;
  };
  part(c.exp, "exp");
  part(c.sqrt, "sqrt");
  part(c.pow, "pow");
  part(c.other, "other");
  return s.empty() ? "0" : s;
}
std::string opt(std::int64_t v) { return v < 0 ? "-" : std::to_string(v); }
}  // namespace
}  // namespace detail

std::string op_count_report() {
  std::ostringstream os;
  os << "# Operation counts per control step: Table 11.1, counted\n\n"
        "Each law is instantiated with `CountingScalar` (include/tmtj/analysis/op_count.hpp), a\n"
        "double that counts every operation done on it, and one steady-state `update()` is run\n"
        "with N = M (the third step: F_prev is then nonzero on every axis, so TMTJ evaluates\n"
        "its exp on every axis). mul = products, add = additions and subtractions, div =\n"
        "divisions, trans. = transcendental calls (exp, sqrt, pow, ...; the chapter counts\n"
        "none). Not flops, listed apart: abs and negation (sign-bit operations). Not counted:\n"
        "comparisons (min / max, the clip to [0, 1], select).\n\n"
        "What a step includes: e, edot and J are inputs. Computing e = x_des - x (N sub) and\n"
        "edot = xdot_des - J qdot (N^2 mul, N^2 add) is the caller's work, not included, as in\n"
        "the chapter; MB's H, C and Jdot qdot come from the model, also not included. The\n"
        "real-time guards (finiteness checks of e, edot, J, MB's model terms, Q and F) and\n"
        "MB's LU condition estimate are counted and shown apart.\n\n";

  os << "## Our closed forms (law arithmetic, fixed-size, N <= 7)\n\n"
        "s2 = (N-1)N(2N-1)/6 = N^3/3 - N^2/2 + N/6 (the LU's rank-1 updates), s1 = N(N-1)/2.\n\n"
        "| law | gains | mul | add | div | trans. | abs, neg |\n"
        "| --- | --- | --- | --- | --- | --- | --- |\n"
        "| TJ | diagonal (chapter) | N^2 + 2N | N^2 | 0 | 0 | 0 |\n"
        "| TJ | full | 3N^2 | 3N^2 - 2N | 0 | 0 | 0 |\n"
        "| MTJ | diagonal (chapter) | N^2 + 5N | N^2 + 2N | 0 | N exp | 2N abs, N neg |\n"
        "| MTJ | full | 3N^2 + 3N | 3N^2 | 0 | N exp | 2N abs, N neg |\n"
        "| TMTJ, N >= 3 | diagonal (chapter) | N^2 + 10N | N^2 + 5N | N | N exp, N sqrt | N abs, N neg |\n"
        "| TMTJ, N >= 3 | full | 3N^2 + 8N | 3N^2 + 3N | N | N exp, N sqrt | N abs, N neg |\n"
        "| TMTJ, N <= 2 | diagonal (chapter) | N^2 + 12N | N^2 + 5N | N | N exp, 2N sqrt | 4N abs, N neg |\n"
        "| TMTJ, N <= 2 | full | 3N^2 + 10N | 3N^2 + 3N | N | N exp, 2N sqrt | 4N abs, N neg |\n"
        "| MB task space (N = 2) | diagonal | 2N^3 + s2 + 2N^2 + N | 2N^3 + s2 + 3N^2 - N | s1 + 2N^2 + N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB task space (N = 2) | full | 2N^3 + s2 + 4N^2 - N | 2N^3 + s2 + 5N^2 - 3N | s1 + 2N^2 + N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB task space (3 <= N <= 4) | diagonal | 2N^3 + s2 + 4N^2 + N | 2N^3 + s2 + 7N^2 - 3N | s1 + 3N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB task space (3 <= N <= 4) | full | 2N^3 + s2 + 6N^2 - N | 2N^3 + s2 + 9N^2 - 5N | s1 + 3N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB joint space | diagonal | s2 + 3N^2 | s2 + 4N^2 | s1 + 2N | 0 | N(N+1)/2 + N^2 abs |\n"
        "| MB joint space | full | s2 + 5N^2 - 2N | s2 + 6N^2 - 2N | s1 + 2N | 0 | N(N+1)/2 + N^2 abs |\n\n"
        "TJ, MTJ and TMTJ form J^T F as N column dot products at every size (step_guard.hpp's\n"
        "write_transpose_command). Outside those ranges the other products use Eigen's\n"
        "kernels: at N = 8 (and for every dynamic-size instantiation) Eigen switches\n"
        "matrix-vector products (full gains, MB) to its GEMV kernel (N^2 + N + 2 mul, N^2 + N\n"
        "add per product: it scales by alpha and accumulates onto the destination), and MB's\n"
        "solves with N right-hand sides are cut in\n"
        "panels of 4 with a GEBP update below each panel for N >= 5. At N = 2 those two solves\n"
        "go column by column (vector solves: a division per pivot and column, 4N^2 fewer\n"
        "products than the blocked kernel, which multiplies even the unit diagonal's 1 / 1;\n"
        "lu_solver.hpp says why only there). At 3 <= N <= 4 LuSolver runs the blocked\n"
        "kernel's one-panel loop itself, in its order (the same bits), without those products\n"
        "by 1 and the last row's subtraction of 0: 2N^2 mul and 2N add fewer (`expected_law_ops()` in\n"
        "op_count.hpp spells out every term; tests/test_op_count.cpp checks it for N = 1..8).\n"
        "Guards: the finiteness check of inputs and outputs sums x - x over each block (0\n"
        "exactly when all entries are finite; k sub + k - 1 add for k entries): 2N^2 + 8N - 5\n"
        "for TJ, MTJ, TMTJ (e, edot, J; Q, F) and 4N^2 + 14N - 9 for MB (also xddot_des,\n"
        "Jdot qdot, H, C). MB's condition estimate (rcond(), a few more triangular solves)\n"
        "depends on J.\n\n";

  os << "## Counted, fixed-size, N = 1..8, beside the chapter\n\n"
        "mul / add (div, transcendental) of the law's own arithmetic; `chapter` = Table 11.1\n"
        "(mul / add; a dash: no formula given).\n\n";
  auto cell = [](const OpCounts& c) {
    std::string s = std::to_string(c.mul) + " / " + std::to_string(c.add);
    if (c.div != 0 || c.transcendental() != 0)
      s += " (" + std::to_string(c.div) + " div, " + detail::fmt_trans(c) + ")";
    return s;
  };
  for (CountedLaw l : kCountedLaws) {
    os << "### " << to_string(l) << "\n\n"
       << "| N | diagonal gains (chapter's) | full gains | chapter | guards (add) |"
       << (is_mb(l) ? " rcond estimate (mul / add / div) |" : "") << "\n"
       << "| --- | --- | --- | --- | --- |" << (is_mb(l) ? " --- |" : "") << "\n";
    for (int n = 1; n <= kMaxCountedN; ++n) {
      const LawOpCount d = count_law_ops(l, n, GainPath::diagonal, Sizing::fixed);
      const LawOpCount f = count_law_ops(l, n, GainPath::full, Sizing::fixed);
      const ChapterCount ch = chapter_count(l, n);
      os << "| " << n << " | " << cell(d.law_ops()) << " | " << cell(f.law_ops()) << " | "
         << detail::opt(ch.mul) << " / " << detail::opt(ch.add);
      if (l == CountedLaw::mtj) os << " (table: " << chapter_table_mtj_mul(n) << " mul)";
      os << " | " << d.guards.add << " |";
      if (is_mb(l))
        os << " " << d.rcond.mul << " / " << d.rcond.add << " / " << d.rcond.div << " |";
      os << "\n";
    }
    os << "\n";
  }

  os << "## Dynamic-size instantiation (Eigen::Dynamic), counted, mul / add\n\n"
        "The same laws with run-time sizes: J^T F as at fixed sizes; the other matrix-vector\n"
        "products (full gains, MB) go through Eigen's GEMV kernel (above), a few more\n"
        "multiplications per product than the fixed-size types.\n\n"
        "| law, gains | N = 1 | 2 | 3 | 4 | 5 | 6 | 7 | 8 |\n"
        "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (CountedLaw l : kCountedLaws) {
    for (GainPath g : {GainPath::diagonal, GainPath::full}) {
      os << "| " << to_string(l) << ", " << (g == GainPath::diagonal ? "diagonal" : "full") << " |";
      for (int n = 1; n <= kMaxCountedN; ++n) {
        const OpCounts c = count_law_ops(l, n, g, Sizing::dynamic).law_ops();
        os << " " << c.mul << " / " << c.add << " |";
      }
      os << "\n";
    }
  }
  os << "\n## Why ours differ from the chapter's\n\n"
        "- TJ with full gains is exactly Table 11.1 (3N^2 / 3N^2 - 2N, fixed-size N <= 7): Kp e\n"
        "  and Kd edot are N^2 products each, J^T F another N^2. The chapter's own gains are\n"
        "  diagonal (diag(30, 30), diag(60, 60)); TaskGains then multiplies the diagonals only,\n"
        "  N^2 + 2N / N^2, which is what the chapter's experiments really need.\n"
        "- MTJ: the text says 3N^2 + N + 2 / 3N^2 - N + 1, Table 11.1 prints 3N^2 + 2 mul. Ours\n"
        "  (full gains) is 3N^2 + 3N / 3N^2 = TJ + Kt F_prev (N mul, N add) + the switching\n"
        "  gain, which costs 2 mul and 1 add per axis (|e_i| / emax_i + |edot_i| / edotmax_i,\n"
        "  as products with stored reciprocals). The chapter's +2 and +1 are one axis's worth:\n"
        "  counted N times they turn its formula into ours (3N^2 + N + 2N, 3N^2 - N + N). Its\n"
        "  N exp calls are not in the chapter's count.\n"
        "- TMTJ has no formula in the chapter (\"extremely low computational needs\"). Per axis\n"
        "  it adds to MTJ's structure the ratio u_i (1/r) / F_prev,i (1 mul, 1 div), the power\n"
        "  s = 1.5 as a sqrt(a) (1 sqrt + 1 mul, no pow) and the Butterworth filter of eq 11.23\n"
        "  (5 mul, 4 add): about 5N operations more than MTJ, still O(N^2) overall. At N <= 2\n"
        "  the power is regrouped as (c^1.5 / F_prev^2) sqrt|F_prev|, c = |u| / r, so that the\n"
        "  step's chain through F_prev loses a square root (tmtj.hpp): 2 mul, 1 sqrt and 3 abs\n"
        "  more per axis (2 abs for its range check on |F_prev|; a sign-bit clear, one in\n"
        "  double), bought for latency (docs/performance.md).\n"
        "- MB: the chapter assumes J^-1 and Jdot available symbolically (not counted) and forms\n"
        "  Hhat = J^-T H J^-1 by matrix products, 2N^3 of its 2N^3 + 7N^2. We never invert:\n"
        "  J is LU-factorised every step (s2 ~ N^3/3 multiply-adds, N(N-1)/2 div) and each\n"
        "  J^-1, J^-T is two triangular solves; Hhat is two solves with N right-hand sides\n"
        "  (2N^3 + 2N^2 multiply-adds: the chapter's 2N^3 again). So the task-space form costs\n"
        "  the chapter's MB plus the LU, about 2.3N^3. The joint-space form evaluates the same\n"
        "  law with vector solves only, s2 + 3N^2 mul, below the chapter's MB for every N >= 1.\n"
        "  Jdot qdot is an input from the model (the chapter's \"Jdot available\").\n"
        "- MB's additions are printed \"2N + 5N^2 - 4N\" in Table 11.1; read as 2N^3 + 5N^2 - 4N\n"
        "  (a lost exponent: 2N^3 multiplications in products come with about 2N^3 additions).\n"
        "- The guards and MB's rcond() are not in the chapter: they are what keeps a step from\n"
        "  ever returning a non-finite command or inverting a singular J.\n";
  return os.str();
}


}  // namespace tmtj::opcount

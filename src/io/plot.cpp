#include "tmtj/io/plot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <system_error>

#include "tmtj/io/csv.hpp"
#include "tmtj/io/text_file.hpp"

extern char** environ;

namespace tmtj {

namespace fs = std::filesystem;

namespace {

// ---- layout (fractions of the canvas) --------------------------------------------------------

constexpr int kWidth = 1600;                        ///< px
constexpr int kRowHeight = 400;                     ///< px per law row (figure)
constexpr int kKtRowHeight = 300;                   ///< px per law row (Kt)
constexpr int kTitleHeight = 40;                    ///< px above the rows
constexpr int kAxisHeight = 50;                     ///< px below the rows (the time axis)
constexpr double kLeft0 = 0.055, kLeft1 = 0.465;    ///< torque panel, x
constexpr double kRight0 = 0.545, kRight1 = 0.945;  ///< error panel, x
constexpr int kRowTopGap = 60;                      ///< px above each panel: its heading and key
constexpr int kRowBottomGap = 24;                   ///< px below each panel

/// Okabe-Ito colours: distinguishable in colour and greyscale, and by colour-blind readers.
constexpr const char* kColours[] = {"#0072B2", "#D55E00", "#009E73", "#CC79A7",
                                    "#E69F00", "#56B4E9", "#000000"};

const char* colour(std::size_t i) { return kColours[i % std::size(kColours)]; }

// ---- text -----------------------------------------------------------------------------------

/// A gnuplot double-quoted string literal.
std::string quote(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out.push_back('\\');
    out.push_back(c);
  }
  return out + "\"";
}

/// A gnuplot single-quoted string literal (no escapes; '' stands for ').
std::string quote_path(const fs::path& p) {
  std::string out = "'";
  for (char c : p.string()) {
    if (c == '\'') out.push_back('\'');
    out.push_back(c);
  }
  return out + "'";
}

/// 4 significant digits, for text a reader sees.
std::string short_text(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

/// "MTJ" for a label that is its law's name, else "label (MTJ)".
std::string law_title(const LawSpec& spec) {
  std::string kind(to_string(spec.kind));
  std::transform(kind.begin(), kind.end(), kind.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return spec.label == to_string(spec.kind) ? kind : spec.label + " (" + kind + ")";
}

/// "a) ", "b) ", ... as in the chapter's captions.
std::string row_letter(std::size_t row) {
  return std::string(1, static_cast<char>('a' + row % 26)) + ") ";
}

/// "e_{x}" -> enhanced-text name of an axis quantity.
std::string greek(std::string_view name) { return name == "theta" ? "θ" : std::string(name); }

std::string subscripted(std::string_view base, std::string_view sub) {
  return std::string(base) + "_{" + greek(sub) + "}";
}

// ---- data ranges ----------------------------------------------------------------------------

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool usable() const { return hi > lo; }
  /// Widened by 5 % each way; a flat or empty range becomes a unit one around its value.
  Range padded() const {
    if (usable()) return {lo - 0.05 * (hi - lo), hi + 0.05 * (hi - lo)};
    return lo == hi ? Range{lo - 1, hi + 1} : Range{-1, 1};
  }
  std::string text() const { return "[" + num(lo) + ":" + num(hi) + "]"; }
};

/// Widens two ranges so that 0 lies at the same height on both axes (y1 and y2), so an
/// angle error of 0 is drawn on the position error's 0 line.
void align_zero(Range& a, Range& b) {
  a.lo = std::min(a.lo, 0.0), a.hi = std::max(a.hi, 0.0);
  b.lo = std::min(b.lo, 0.0), b.hi = std::max(b.hi, 0.0);
  const double below = std::max(-a.lo / (a.hi - a.lo), -b.lo / (b.hi - b.lo));
  const double above = std::max(a.hi / (a.hi - a.lo), b.hi / (b.hi - b.lo));
  const double sa = a.hi - a.lo, sb = b.hi - b.lo;
  a = {-below * sa, above * sa};
  b = {-below * sb, above * sb};
}

/// Range of rows [r0, r1) of a log matrix over the valid samples of one run.
Range run_range(const LawRun& run, const Eigen::MatrixXd SimLog::*field, Eigen::Index r0,
                Eigen::Index r1) {
  Range out;
  const SimLog& log = run.result.log;
  const Eigen::MatrixXd& m = log.*field;
  for (Eigen::Index k = 0; k < log.samples; ++k)
    for (Eigen::Index i = r0; i < std::min(r1, m.rows()); ++i) out.add(m(i, k));
  return out;
}

/// Rows whose data spans are within this factor of each other share one y range, so they
/// compare at a glance; a row far larger (TJ's errors, MB's first-step torque) gets its own
/// and does not flatten the others.
constexpr double kShareFactor = 3.0;

double span(const Range& r) { return r.usable() ? r.hi - r.lo : 0.0; }

Range merged(Range a, const Range& b) {
  a.add(b.lo), a.add(b.hi);
  return a;
}

/// Whether a row with ranges `row` (one per y axis) may join a group with ranges `group`.
bool alike(const std::vector<Range>& group, const std::vector<Range>& row) {
  for (std::size_t j = 0; j < row.size(); ++j) {
    const double g = span(merged(group[j], row[j])), r = span(row[j]);
    if (!(r > 0.0 && g <= kShareFactor * r && span(group[j]) > 0.0 &&
          g <= kShareFactor * span(group[j])))
      return false;
  }
  return true;
}

/// The y ranges each row is drawn with (`rows[i]`: its data's ranges, one per y axis):
/// rows grouped greedily by decreasing span share the union of their group's ranges, padded;
/// with two axes their zeros are aligned.
std::vector<std::vector<Range>> row_ranges(const std::vector<std::vector<Range>>& rows) {
  std::vector<std::size_t> order(rows.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&rows](std::size_t a, std::size_t b) {
    return span(rows[a][0]) > span(rows[b][0]);
  });
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::vector<Range>> unions;
  for (std::size_t i : order) {
    if (!groups.empty() && alike(unions.back(), rows[i])) {
      groups.back().push_back(i);
      for (std::size_t j = 0; j < rows[i].size(); ++j)
        unions.back()[j] = merged(unions.back()[j], rows[i][j]);
    } else {
      groups.push_back({i});
      unions.push_back(rows[i]);
    }
  }
  std::vector<std::vector<Range>> out(rows.size());
  for (std::size_t g = 0; g < groups.size(); ++g) {
    std::vector<Range> r = unions[g];
    for (Range& axis : r) axis = axis.padded();
    if (r.size() == 2) align_zero(r[0], r[1]);
    for (std::size_t i : groups[g]) out[i] = r;
  }
  return out;
}

// ---- data blocks ----------------------------------------------------------------------------
//
// Each run's plotted columns go into the script once, as an inline data block `$run<i>`:
//   1: t [s]   2 .. n+1: Q_a,i   n+2 .. n+m+1: e_a   n+m+2 .. n+2m+1: Kt_a
// so gnuplot parses them once and the figures do not depend on any other file.

struct Layout {
  Eigen::Index n, m;
  int torque(Eigen::Index i) const { return static_cast<int>(2 + i); }
  int error(Eigen::Index a) const { return static_cast<int>(2 + n + a); }
  int kt(Eigen::Index a) const { return static_cast<int>(2 + n + m + a); }
};

std::string block_name(std::size_t run) { return "$run" + std::to_string(run); }

/// 7 significant digits: far below a pixel, and a small script.
void append_value(std::string& out, double v) {
  char buf[32];
  const int len = std::snprintf(buf, sizeof buf, " %.7g", v);
  out.append(buf, static_cast<std::size_t>(std::max(0, len)));
}

void data_block(std::string& s, const SimLog& log, std::size_t run) {
  s += block_name(run) + " << EOD\n";
  for (Eigen::Index k = 0; k < log.samples; ++k) {
    append_value(s, log.t(k));
    for (Eigen::Index i = 0; i < log.Q_applied.rows(); ++i) append_value(s, log.Q_applied(i, k));
    for (Eigen::Index a = 0; a < log.e.rows(); ++a) append_value(s, log.e(a, k));
    for (Eigen::Index a = 0; a < log.Kt.rows(); ++a) append_value(s, log.Kt(a, k));
    s += '\n';
  }
  s += "EOD\n";
}

// ---- script ---------------------------------------------------------------------------------

/// One panel's placement in screen coordinates.
struct Box {
  double x0, x1, y0, y1;
};

struct Canvas {
  int height;  ///< px
  int row_px;  ///< px per row
};

Canvas canvas(std::size_t rows, int row_px) {
  return {static_cast<int>(rows) * row_px + kTitleHeight + kAxisHeight, row_px};
}

/// The panel of row `row` spanning [x0, x1] of the width.
Box row_box(const Canvas& c, std::size_t row, double x0, double x1) {
  const double H = static_cast<double>(c.height);
  const double top = H - kTitleHeight - static_cast<double>(row) * c.row_px;  // px from bottom
  const double bottom = top - c.row_px;
  return {x0, x1, (bottom + kRowBottomGap) / H, (top - kRowTopGap) / H};
}

void place(std::string& s, const Box& b) {
  s += "set lmargin at screen " + num(b.x0) + "; set rmargin at screen " + num(b.x1) + "\n";
  s += "set bmargin at screen " + num(b.y0) + "; set tmargin at screen " + num(b.y1) + "\n";
}

/// Characters a reader sees: a UTF-8 sequence counted once, and in enhanced text (the keys)
/// the markup ('_', '^', braces) dropped.
std::size_t visible_chars(std::string_view s, bool enhanced) {
  std::size_t n = 0;
  for (char c : s) {
    if (enhanced && (c == '_' || c == '^' || c == '{' || c == '}')) continue;
    if ((static_cast<unsigned char>(c) & 0xC0) == 0x80) continue;  // UTF-8 continuation
    ++n;
  }
  return n;
}

/// Widths of the 11 pt font at this canvas size, on the generous side, so that the estimates
/// below err towards "does not fit". Measured on the figures: about 6.9 px per character of a
/// heading, and 74 px per key entry of four visible characters (its sample included).
constexpr double kHeadingCharPx = 7.5;  ///< px per character of a heading
constexpr double kKeyCharPx = 9.0;      ///< px per character of a key entry

/// The horizontal key above a graph, estimated as gnuplot lays it out: every column as wide as
/// the widest title, its line sample (samplen 2.5) and spacing; as many columns as fit in the
/// graph's width.
struct KeyExtent {
  int rows = 0;         ///< rows of entries
  double width_px = 0;  ///< width of the widest row
};

KeyExtent key_extent(const std::vector<std::string>& titles, double graph_px) {
  if (titles.empty()) return {};
  std::size_t widest = 0;
  for (const std::string& t : titles) widest = std::max(widest, visible_chars(t, true));
  const double column_px = (static_cast<double>(widest) + 5.0) * kKeyCharPx;
  const std::size_t fit = std::max<std::size_t>(1, static_cast<std::size_t>(graph_px / column_px));
  const std::size_t columns = std::min(fit, titles.size());
  return {static_cast<int>((titles.size() + columns - 1) / columns),
          static_cast<double>(columns) * column_px};
}

/// The row's heading above the graph's top-left corner, the key above its top-right corner,
/// so neither covers data. The heading shares the key's line when both fit on it; otherwise
/// (many entries, as for a 7-joint arm) it goes above the key's rows.
void heading(std::string& s, const std::string& text, const std::vector<std::string>& key_titles,
             const Box& box) {
  const double graph_px = (box.x1 - box.x0) * kWidth;
  const KeyExtent key = key_extent(key_titles, graph_px);
  const double text_px = static_cast<double>(visible_chars(text, false)) * kHeadingCharPx;
  const bool same_line = key.rows <= 1 && text_px + key.width_px + 2.0 * kKeyCharPx <= graph_px;
  const double offset = same_line ? 0.9 : 0.9 + 1.25 * key.rows;
  s += "set label 2 " + quote(text) + " at graph 0, graph 1 left offset 0, char " + num(offset) +
       " noenhanced\n";
}

void time_axis(std::string& s, bool bottom_row, double duration) {
  s += "set xrange [0:" + num(duration) + "]\n";
  s += bottom_row ? "set format x '%g'; set xlabel 't [s]'\n" : "set format x ''; unset xlabel\n";
}

void begin_figure(std::string& s, const std::string& terminal, const std::string& file, int height,
                  const std::string& title) {
  s += "reset\nset encoding utf8\n";
  s += terminal + " size " + std::to_string(kWidth) + "," + std::to_string(height) +
       " font 'sans,11'\n";
  s += "set output " + quote_path(file) + "\n";
  s += "set multiplot\n";
  s += "set label 999 " + quote(title) + " at screen 0.5, screen " +
       num(1.0 - 0.5 * kTitleHeight / static_cast<double>(height)) +
       " center font 'sans,13' noenhanced\n";
  s += "set grid lc rgb '#dddddd' lw 1\nset border lw 1\nset tics out nomirror\n";
  s += "set key horizontal right bottom at graph 1, graph 1 nobox samplen 2.5 width -1 "
       "maxrows 1\n";
}

void end_figure(std::string& s) { s += "unset multiplot\nset output\n"; }

/// `plot` clause for one column of a run's data block.
std::string series(std::size_t run, int column, std::size_t colour_index, const std::string& title,
                   const char* axes = "axes x1y1") {
  return block_name(run) + " using 1:" + std::to_string(column) + " " + axes + " title " +
         quote(title) + " with lines lw 1.5 lc rgb '" + colour(colour_index) + "'";
}

void divergence_mark(std::string& s, const LawRun& run) {
  if (!run.result.diverged) return;
  s += "set arrow 1 from " + num(run.result.diverged_time) + ", graph 0 to " +
       num(run.result.diverged_time) + ", graph 1 nohead lc rgb '#cc0000' dt 2\n";
  s += "set label 1 " + quote("diverged at t = " + num(run.result.diverged_time) + " s") +
       " at graph 0.02, graph 0.92 tc rgb '#cc0000'\n";
}

/// A faint vertical line at t_after: the metrics' "after the transient" window starts there.
void t_after_mark(std::string& s, const SimConfig& sim) {
  if (!(sim.t_after > 0.0 && sim.t_after < sim.duration)) return;
  s += "set arrow 3 from " + num(sim.t_after) + ", graph 0 to " + num(sim.t_after) +
       ", graph 1 nohead lc rgb '#888888' dt 3 lw 1\n";
  s += "set label 3 't_{after}' at " + num(sim.t_after) +
       ", graph 0.05 left offset char 0.4, 0 tc rgb '#666666'\n";
}

void clear_marks(std::string& s) {
  s += "unset arrow 1; unset label 1; unset arrow 3; unset label 3\n";
}

struct FigureData {
  const ExperimentResult& result;
  std::vector<CsvColumn> cols;  ///< for the units
  Layout layout;
  std::vector<Range> torque;               ///< per run: the torque panel's y range
  std::vector<std::vector<Range>> errors;  ///< per run: position (y1) [, angle (y2)] ranges
  bool has_angle;

  const std::string& unit(const std::string& column) const {
    for (const CsvColumn& c : cols)
      if (c.name == column) return c.unit;
    throw PlotError("plot: no column " + column);
  }
};

FigureData figure_data(const ExperimentResult& r) {
  const Model& model = *r.model;
  const Eigen::Index pd = model.position_dim();
  const bool has_angle = model.task_dim() > pd;
  std::vector<std::vector<Range>> torque, errors;
  for (const LawRun& run : r.runs) {
    torque.push_back({run_range(run, &SimLog::Q_applied, 0, model.dof())});
    errors.push_back({run_range(run, &SimLog::e, 0, pd)});
    if (has_angle) errors.back().push_back(run_range(run, &SimLog::e, pd, model.task_dim()));
  }
  FigureData d{r,  csv_columns(model), {model.dof(), model.task_dim()},
               {}, row_ranges(errors), has_angle};
  for (const std::vector<Range>& t : row_ranges(torque)) d.torque.push_back(t[0]);
  return d;
}

std::string join_plot(const std::vector<std::string>& clauses) {
  std::string out = "plot ";
  for (std::size_t i = 0; i < clauses.size(); ++i) out += (i ? ", \\\n  " : "") + clauses[i];
  return out + "\n";
}

void torque_panel(std::string& s, const FigureData& d, std::size_t run, const Box& box,
                  bool bottom) {
  const Model& model = *d.result.model;
  const LawRun& r = d.result.runs[run];
  place(s, box);
  time_axis(s, bottom, d.result.scenario.sim.duration);
  bool mixed = false;
  for (Eigen::Index i = 0; i < model.dof(); ++i) mixed = mixed || model.joint_is_prismatic(i);
  // Each entry names its unit only where the axis holds two (a prismatic joint among them).
  std::vector<std::string> titles;
  for (Eigen::Index i = 0; i < model.dof(); ++i) {
    const std::string j = std::to_string(i + 1);
    titles.push_back("Q_{a," + j + "}" + (mixed ? " [" + d.unit("Q_a" + j) + "]" : ""));
  }
  heading(s, row_letter(run) + law_title(r.spec) + ": applied joint torques", titles, box);
  s += "set ylabel " + quote(mixed ? "Q_{a} [N m], [N]" : "Q_{a} [N m]") + "\n";
  s += "set yrange " + d.torque[run].text() + "\nunset y2tics; unset y2label\n";
  divergence_mark(s, r);
  std::vector<std::string> clauses;
  for (Eigen::Index i = 0; i < model.dof(); ++i)
    clauses.push_back(series(run, d.layout.torque(i), static_cast<std::size_t>(i),
                             titles[static_cast<std::size_t>(i)]));
  s += join_plot(clauses);
  clear_marks(s);
}

void error_panel(std::string& s, const FigureData& d, std::size_t run, const Box& box,
                 bool bottom) {
  const Model& model = *d.result.model;
  const LawRun& r = d.result.runs[run];
  const std::vector<std::string> axes = model.task_names();
  place(s, box);
  time_axis(s, bottom, d.result.scenario.sim.duration);
  // Each entry names its unit (so its axis) only where there are two axes, [m] and [rad].
  std::vector<std::string> titles;
  for (const std::string& a : axes)
    titles.push_back(subscripted("e", a) + (d.has_angle ? " [" + d.unit("e_" + a) + "]" : ""));
  heading(s, row_letter(run) + law_title(r.spec) + ": end-effector errors", titles, box);
  s += "set ylabel 'position error [m]'\nset yrange " + d.errors[run][0].text() + "\n";
  if (d.has_angle) {
    const std::string c =
        std::string("'") + colour(static_cast<std::size_t>(model.position_dim())) + "'";
    s += "set y2tics tc rgb " + c + "; set y2label 'angle error e_{θ} [rad] (this axis)' tc rgb " +
         c + "; set y2range " + d.errors[run][1].text() + "\n";
  } else {
    s += "unset y2tics; unset y2label\n";
  }
  t_after_mark(s, d.result.scenario.sim);
  divergence_mark(s, r);
  std::vector<std::string> clauses;
  for (std::size_t a = 0; a < axes.size(); ++a) {
    const Eigen::Index ai = static_cast<Eigen::Index>(a);
    const bool angle = ai >= model.position_dim();
    clauses.push_back(series(run, d.layout.error(ai), a, titles[a], angle ? "axes x1y2" : "axes x1y1"));
  }
  s += join_plot(clauses);
  clear_marks(s);
}

const std::string& figure_title(const Scenario& sc) { return sc.title.empty() ? sc.id : sc.title; }

void main_figure(std::string& s, const FigureData& d, const std::string& terminal,
                 const std::string& file) {
  const std::size_t rows = d.result.runs.size();
  const Canvas c = canvas(rows, kRowHeight);
  begin_figure(s, terminal, file, c.height, figure_title(d.result.scenario));
  for (std::size_t run = 0; run < rows; ++run) {
    torque_panel(s, d, run, row_box(c, run, kLeft0, kLeft1), run + 1 == rows);
    error_panel(s, d, run, row_box(c, run, kRight0, kRight1), run + 1 == rows);
  }
  end_figure(s);
}

bool has_switching_gain(const LawRun& run) {
  return run.spec.kind == LawKind::mtj || run.spec.kind == LawKind::tmtj;
}

void kt_panel(std::string& s, const FigureData& d, std::size_t run, std::size_t row, const Box& box,
              bool bottom) {
  const std::vector<std::string> axes = d.result.model->task_names();
  place(s, box);
  time_axis(s, bottom, d.result.scenario.sim.duration);
  std::vector<std::string> titles;  // no units: the gains are pure numbers (the axis says [-])
  for (const std::string& a : axes) titles.push_back("K_{t," + greek(a) + "}");
  heading(s, row_letter(row) + law_title(d.result.runs[run].spec) + ": switching gains", titles,
          box);
  s += "set ylabel 'K_{t,ii} [-]'\nset yrange [-0.03:1.05]\nunset y2tics; unset y2label\n";
  divergence_mark(s, d.result.runs[run]);
  std::vector<std::string> clauses;
  for (std::size_t a = 0; a < axes.size(); ++a)
    clauses.push_back(series(run, d.layout.kt(static_cast<Eigen::Index>(a)), a, titles[a]));
  s += join_plot(clauses);
  clear_marks(s);
}

void kt_figure(std::string& s, const FigureData& d, const std::string& terminal,
               const std::string& file) {
  std::vector<std::size_t> runs;
  for (std::size_t i = 0; i < d.result.runs.size(); ++i)
    if (has_switching_gain(d.result.runs[i])) runs.push_back(i);
  const Canvas c = canvas(runs.size(), kKtRowHeight);
  begin_figure(s, terminal, file, c.height, figure_title(d.result.scenario) + ": switching gains");
  for (std::size_t row = 0; row < runs.size(); ++row)
    kt_panel(s, d, runs[row], row, row_box(c, row, kLeft0, kRight1), row + 1 == runs.size());
  end_figure(s);
}

struct Output {
  std::string terminal;
  const char* extension;
};

std::vector<Output> outputs(const PlotOptions& o) {
  std::vector<Output> out;
  if (o.png) out.push_back({"set terminal pngcairo enhanced background rgb 'white'", ".png"});
  if (o.svg) out.push_back({"set terminal svg enhanced background rgb 'white'", ".svg"});
  return out;
}

bool any_switching_gain(const ExperimentResult& r) {
  return std::any_of(r.runs.begin(), r.runs.end(), has_switching_gain);
}

std::vector<fs::path> planned_files(const ExperimentResult& r, const fs::path& dir,
                                    const PlotOptions& o) {
  std::vector<fs::path> files;
  for (const Output& out : outputs(o)) {
    files.push_back(dir / (std::string("figure") + out.extension));
    if (any_switching_gain(r)) files.push_back(dir / (std::string("kt") + out.extension));
  }
  return files;
}

// ---- running gnuplot ------------------------------------------------------------------------

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// A file name in `dir` no other process uses: "<stem>-<pid>-<random><ext>".
fs::path scratch_name(const fs::path& dir, const char* stem, const char* ext) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char name[96];
  std::snprintf(name, sizeof name, ".%s-%ld-%08llx%s", stem, static_cast<long>(::getpid()),
                static_cast<unsigned long long>(rng() & 0xffffffffULL), ext);
  return dir / name;
}

/// Runs `gnuplot script` with stdout and stderr into `log`; returns the exit status (wait(2)
/// form). Throws PlotError when gnuplot cannot be started.
int spawn_gnuplot(const std::string& gnuplot, const std::vector<std::string>& args,
                  const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(),
                                   O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  std::vector<std::string> argv_s{gnuplot};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, gnuplot.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0)
    throw PlotError("cannot run '" + gnuplot + "': " + std::strerror(rc) +
                    (rc == ENOENT ? " (gnuplot is not installed or not in PATH; install it, "
                                    "e.g. apt-get install gnuplot-nox, or skip the figures)"
                                  : ""));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) throw PlotError(std::string("waitpid(gnuplot): ") + std::strerror(errno));
  return status;
}

/// Removes the files on scope exit.
struct ScratchFiles {
  std::vector<fs::path> files;
  ~ScratchFiles() {
    std::error_code ec;
    for (const fs::path& f : files) fs::remove(f, ec);
  }
};

/// Runs gnuplot on `script` (written into `dir` and removed afterwards, with its log).
void run_script(const std::string& gnuplot, const fs::path& dir, const std::string& script,
                const std::string& what) {
  ScratchFiles scratch{{scratch_name(dir, "plot", ".gp"), scratch_name(dir, "plot", ".log")}};
  write_text_file(scratch.files[0], script);
  const int status = spawn_gnuplot(gnuplot, {scratch.files[0].string()}, scratch.files[1]);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw PlotError("gnuplot failed on the figures of " + what + ":\n" +
                    read_file(scratch.files[1]));
}

void check_written(const std::vector<fs::path>& files) {
  for (const fs::path& f : files)
    if (!fs::exists(f)) throw PlotError("gnuplot did not write " + f.string());
}

// ---- the design diagram ---------------------------------------------------------------------

/// $design: kt, E_rel case 1, E_rel case 2.
void design_block(std::string& s, const std::vector<DesignPoint>& curve) {
  s += "$design << EOD\n";
  for (const DesignPoint& p : curve) {
    append_value(s, p.kt);
    append_value(s, p.e_rel_case1);
    append_value(s, p.e_rel_case2);
    s += '\n';
  }
  s += "EOD\n";
}

/// The E_rel axis: the data's range, with 0 and (case 1) 1 included, the chapter's range.
Range design_range(const std::vector<DesignPoint>& curve, int column) {
  Range x;
  x.add(0.0);
  if (column == 2) x.add(1.0);
  for (const DesignPoint& p : curve) x.add(column == 2 ? p.e_rel_case1 : p.e_rel_case2);
  return x;
}

void design_panel(std::string& s, const Box& box, int column, const std::string& title,
                  double e_rel_at_half, const Range& x) {
  place(s, box);
  const std::string marker = "k_t = 0.5: E_{rel} = " + short_text(e_rel_at_half);
  heading(s, title, {marker}, box);
  s += "set xlabel 'E_{rel} [-]'\nset ylabel 'k_{t,ii} [-]'\nset yrange [0:1]\n";
  s += "set xrange " + x.text() + "\n";
  s += "set format x '%g'\nunset y2tics; unset y2label\n";
  s += "set arrow 4 from graph 0, first 0.5 to " + num(e_rel_at_half) +
       ", first 0.5 nohead lc rgb '#888888' dt 3\n";
  s += "set arrow 5 from " + num(e_rel_at_half) + ", graph 0 to " + num(e_rel_at_half) +
       ", first 0.5 nohead lc rgb '#888888' dt 3\n";
  s += "plot $design using " + std::to_string(column) + ":1 notitle with lines lw 1.5 lc rgb '" +
       colour(static_cast<std::size_t>(column - 2)) + "', \\\n  '+' using (" + num(e_rel_at_half) +
       "):(0.5) every ::0::0 title " + quote(marker) +
       " with points pt 7 ps 1.2 lc rgb '#000000'\n";
  s += "unset arrow 4; unset arrow 5\n";
}

void design_figure(std::string& s, const std::vector<DesignPoint>& curve,
                   const std::string& terminal, const std::string& file, double r, double sx) {
  const TuningCheck check = check_tuning(r, sx);
  const Canvas c = canvas(1, kRowHeight + 100);
  const std::string verdict = check.ok() ? "the conditions of Proposition 11.1 hold"
                                         : "the conditions of Proposition 11.1 do NOT hold";
  begin_figure(
      s, terminal, file, c.height,
      "Proposition 11.1, r = " + short_text(r) + ", s = " + short_text(sx) + ": " + verdict);
  design_panel(s, row_box(c, 0, kLeft0, kLeft1), 2, "case 1 (eq 11.17): relative change of F_t",
               e_rel_case1(0.5, r, sx), design_range(curve, 2));
  design_panel(s, row_box(c, 0, kRight0, kRight1), 3,
               "case 2 (eq 11.21): relative change of F_prev", e_rel_case2(0.5, r, sx),
               design_range(curve, 3));
  end_figure(s);
}

}  // namespace

bool has_kt_figure(const ExperimentResult& result) { return any_switching_gain(result); }

bool gnuplot_available(const std::string& gnuplot) {
  const fs::path log = scratch_name(fs::temp_directory_path(), "tmtj-gnuplot-version", ".log");
  ScratchFiles scratch{{log}};
  try {
    const int status = spawn_gnuplot(gnuplot, {"--version"}, log);
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  } catch (const PlotError&) {
    return false;
  }
}

std::string plot_script(const ExperimentResult& result, const fs::path& dir,
                        const PlotOptions& options) {
  const FigureData d = figure_data(result);
  std::string s = "# tmtj: the figures of " + result.scenario.id + "\nset encoding utf8\n";
  for (std::size_t run = 0; run < result.runs.size(); ++run)
    data_block(s, result.runs[run].result.log, run);
  for (const Output& out : outputs(options)) {
    main_figure(s, d, out.terminal, (dir / (std::string("figure") + out.extension)).string());
    if (any_switching_gain(result))
      kt_figure(s, d, out.terminal, (dir / (std::string("kt") + out.extension)).string());
  }
  return s;
}

std::vector<fs::path> plot_experiment(const ExperimentResult& result, const fs::path& dir,
                                      const PlotOptions& options) {
  const std::vector<fs::path> files = planned_files(result, dir, options);
  if (files.empty() || result.runs.empty()) return {};
  const fs::path abs_dir = fs::absolute(dir);
  run_script(options.gnuplot, abs_dir, plot_script(result, abs_dir, options), result.scenario.id);
  check_written(files);
  return files;
}

std::vector<fs::path> plot_design_curve(const std::vector<DesignPoint>& curve, double r, double s,
                                        const fs::path& dir, const PlotOptions& options) {
  std::vector<fs::path> files;
  const fs::path abs_dir = fs::absolute(dir);
  std::string script = "# tmtj: the design diagram of Proposition 11.1\nset encoding utf8\n";
  design_block(script, curve);
  for (const Output& out : outputs(options)) {
    files.push_back(abs_dir / (std::string("design") + out.extension));
    design_figure(script, curve, out.terminal, files.back().string(), r, s);
  }
  if (files.empty()) return files;
  run_script(options.gnuplot, abs_dir, script, "the design diagram");
  check_written(files);
  return files;
}

}  // namespace tmtj

#include "tmtj/io/report.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>

#include "tmtj/io/csv.hpp"
#include "tmtj/io/plot.hpp"
#include "tmtj/io/text_file.hpp"

namespace tmtj {

namespace {

// ---- a small document model, rendered to Markdown and to HTML ---------------------------------

struct Span {
  enum class Kind { text, code, strong, link, verdict };
  Kind kind = Kind::text;
  std::string text;
  std::string target;  ///< link: href; verdict: the verdict's name (CSS class)
};
using Inline = std::vector<Span>;

Span text(std::string s) { return {Span::Kind::text, std::move(s), {}}; }
Span code(std::string s) { return {Span::Kind::code, std::move(s), {}}; }
Span strong(std::string s) { return {Span::Kind::strong, std::move(s), {}}; }
Span link(std::string s, std::string href) {
  return {Span::Kind::link, std::move(s), std::move(href)};
}

struct Table {
  std::vector<std::string> header;
  std::vector<bool> numeric;  ///< right-aligned columns
  std::vector<std::vector<Inline>> rows;
};

struct Block {
  enum class Kind { heading, paragraph, quote, list, table, image };
  Kind kind = Kind::paragraph;
  int level = 0;              ///< heading
  std::string anchor;         ///< heading
  Inline content;             ///< heading, paragraph, quote
  std::vector<Inline> items;  ///< list
  Table table;                ///< table
  std::string src, alt;       ///< image
};

using Document = std::vector<Block>;

Block heading(int level, Inline content, std::string anchor = {}) {
  Block b;
  b.kind = Block::Kind::heading;
  b.level = level;
  b.content = std::move(content);
  b.anchor = std::move(anchor);
  return b;
}

Block paragraph(Inline content) {
  Block b;
  b.content = std::move(content);
  return b;
}

Block quote(Inline content) {
  Block b = paragraph(std::move(content));
  b.kind = Block::Kind::quote;
  return b;
}

Block list(std::vector<Inline> items) {
  Block b;
  b.kind = Block::Kind::list;
  b.items = std::move(items);
  return b;
}

Block table(Table t) {
  Block b;
  b.kind = Block::Kind::table;
  b.table = std::move(t);
  return b;
}

Block image(std::string src, std::string alt) {
  Block b;
  b.kind = Block::Kind::image;
  b.src = std::move(src);
  b.alt = std::move(alt);
  return b;
}

// ---- Markdown ---------------------------------------------------------------------------------

bool alnum_at(std::string_view s, std::size_t i) {
  return i < s.size() && std::isalnum(static_cast<unsigned char>(s[i]));
}

/// Whether a "[" at the start of `s` could open a link: "](", "][" or "]:" follows.
bool starts_link(std::string_view s) {
  for (std::string_view close : {"](", "][", "]:"})
    if (s.find(close) != std::string_view::npos) return true;
  return false;
}

/// Escapes what Markdown would read as markup, and only that, so the source stays readable:
/// always \ ` * | ; "_" unless inside a word (intraword "_" is not emphasis); "[" when a link
/// could follow;
/// "<" before a letter, "/", "!" or "?" (HTML); "#" first in a text.
std::string md_escape(std::string_view s) {
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    bool escape = std::string_view("\\`*|").find(c) != std::string_view::npos;
    if (c == '[') escape = starts_link(s.substr(i));
    if (c == '_') escape = !(i > 0 && alnum_at(s, i - 1) && alnum_at(s, i + 1));
    if (c == '<')
      escape =
          i + 1 < s.size() && (std::isalpha(static_cast<unsigned char>(s[i + 1])) ||
                               std::string_view("/!?").find(s[i + 1]) != std::string_view::npos);
    if (c == '#') escape = i == 0;
    if (escape) out.push_back('\\');
    out.push_back(c);
  }
  return out;
}

std::string md_code(std::string_view s) {
  // A code span cannot escape; use a double backtick fence when the text has one.
  const bool tick = s.find('`') != std::string_view::npos;
  std::string out = tick ? "`` " : "`";
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out + (tick ? " ``" : "`");
}

std::string md_inline(const Inline& spans) {
  std::string out;
  for (const Span& s : spans) {
    switch (s.kind) {
      case Span::Kind::text: out += md_escape(s.text); break;
      case Span::Kind::code: out += md_code(s.text); break;
      case Span::Kind::strong:
      case Span::Kind::verdict: out += "**" + md_escape(s.text) + "**"; break;
      case Span::Kind::link: out += "[" + md_escape(s.text) + "](" + s.target + ")"; break;
    }
  }
  return out;
}

std::string md_table(const Table& t) {
  std::string out = "|";
  for (const std::string& h : t.header) out += " " + md_escape(h) + " |";
  out += "\n|";
  for (std::size_t c = 0; c < t.header.size(); ++c)
    out += (c < t.numeric.size() && t.numeric[c]) ? " ---: |" : " --- |";
  out += "\n";
  for (const auto& row : t.rows) {
    out += "|";
    for (const Inline& cell : row) out.append(" ").append(md_inline(cell)).append(" |");
    out += "\n";
  }
  return out;
}

std::string render_markdown(const Document& doc) {
  std::string out;
  for (const Block& b : doc) {
    switch (b.kind) {
      case Block::Kind::heading:
        // An explicit anchor: renderers derive their own ids from the heading's text.
        if (!b.anchor.empty()) out += "<a id=\"" + b.anchor + "\"></a>\n\n";
        out += std::string(static_cast<std::size_t>(b.level), '#') + " " + md_inline(b.content);
        break;
      case Block::Kind::paragraph: out += md_inline(b.content); break;
      case Block::Kind::quote: out += "> " + md_inline(b.content); break;
      case Block::Kind::list:
        for (std::size_t i = 0; i < b.items.size(); ++i)
          out += (i ? "\n- " : "- ") + md_inline(b.items[i]);
        break;
      case Block::Kind::table:
        out += md_table(b.table);
        out.pop_back();
        break;
      case Block::Kind::image: out += "![" + md_escape(b.alt) + "](" + b.src + ")"; break;
    }
    out += "\n\n";
  }
  return out;
}

// ---- HTML -------------------------------------------------------------------------------------

std::string html_escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out.push_back(c);
    }
  }
  return out;
}

std::string html_inline(const Inline& spans) {
  std::string out;
  for (const Span& s : spans) {
    switch (s.kind) {
      case Span::Kind::text: out += html_escape(s.text); break;
      case Span::Kind::code: out += "<code>" + html_escape(s.text) + "</code>"; break;
      case Span::Kind::strong: out += "<strong>" + html_escape(s.text) + "</strong>"; break;
      case Span::Kind::verdict:
        out += "<span class=\"verdict " + html_escape(s.target) + "\">" + html_escape(s.text) +
               "</span>";
        break;
      case Span::Kind::link:
        out += "<a href=\"" + html_escape(s.target) + "\">" + html_escape(s.text) + "</a>";
        break;
    }
  }
  return out;
}

std::string html_table(const Table& t) {
  const auto cls = [&t](std::size_t c) {
    return (c < t.numeric.size() && t.numeric[c]) ? std::string(" class=\"num\"") : std::string();
  };
  std::string out = "<div class=\"scroll\"><table>\n<thead><tr>";
  for (std::size_t c = 0; c < t.header.size(); ++c)
    out += "<th" + cls(c) + ">" + html_escape(t.header[c]) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  for (const auto& row : t.rows) {
    out += "<tr>";
    for (std::size_t c = 0; c < row.size(); ++c)
      out += "<td" + cls(c) + ">" + html_inline(row[c]) + "</td>";
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>";
}

constexpr const char* kStyle =
    R"(body { font-family: sans-serif; max-width: 1280px; margin: 2em auto; padding: 0 1em; color: #222; line-height: 1.45; }
h1, h2, h3 { line-height: 1.2; } h2 { border-bottom: 1px solid #ccc; padding-bottom: .2em; margin-top: 2em; }
code { font-family: monospace; background: #f3f3f3; padding: 0 .2em; }
.scroll { overflow-x: auto; }
table { border-collapse: collapse; margin: .5em 0 1em; font-size: 90%; }
th, td { border: 1px solid #ccc; padding: .25em .5em; vertical-align: top; text-align: left; }
th { background: #f3f3f3; } td.num, th.num { text-align: right; font-variant-numeric: tabular-nums; white-space: nowrap; }
blockquote { margin: .5em 0; padding: .2em 1em; border-left: 4px solid #ccc; color: #444; }
img { max-width: 100%; height: auto; border: 1px solid #eee; }
.verdict { font-weight: bold; padding: 0 .3em; border-radius: 3px; }
.reproduced { color: #116611; background: #e3f5e3; } .partially { color: #8a5a00; background: #fff1d6; }
.not_reproduced { color: #a01010; background: #fbe3e3; } .not_evaluated { color: #555; background: #eee; })";

std::string render_html(const Document& doc, const std::string& title) {
  std::string out =
      "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
      "<title>" +
      html_escape(title) + "</title>\n<style>\n" + kStyle + "\n</style>\n</head>\n<body>\n";
  for (const Block& b : doc) {
    switch (b.kind) {
      case Block::Kind::heading: {
        const std::string h = "h" + std::to_string(b.level);
        const std::string id = b.anchor.empty() ? "" : " id=\"" + html_escape(b.anchor) + "\"";
        out += "<" + h + id + ">" + html_inline(b.content) + "</" + h + ">";
        break;
      }
      case Block::Kind::paragraph: out += "<p>" + html_inline(b.content) + "</p>"; break;
      case Block::Kind::quote:
        out += "<blockquote>" + html_inline(b.content) + "</blockquote>";
        break;
      case Block::Kind::list:
        out += "<ul>\n";
        for (const Inline& item : b.items) out += "<li>" + html_inline(item) + "</li>\n";
        out += "</ul>";
        break;
      case Block::Kind::table: out += html_table(b.table); break;
      case Block::Kind::image:
        out += "<p><img src=\"" + html_escape(b.src) + "\" alt=\"" + html_escape(b.alt) + "\"></p>";
        break;
    }
    out += "\n";
  }
  return out + "</body>\n</html>\n";
}

// ---- numbers ----------------------------------------------------------------------------------

/// A metric: SI, 4 significant digits, "3.259e-03"; "n/a" when not finite.
std::string si(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3e", v);
  return buf;
}

/// A setting or a dimensionless ratio, shortest form to 4 digits: "0.01", "1.873".
std::string short_num(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string with_unit(double v, std::string_view unit) {
  if (unit == "-" || unit.empty()) return short_num(v);
  return si(v) + " " + std::string(unit);
}

std::string vector_text(const Eigen::VectorXd& v, const std::vector<std::string>& units) {
  std::string out = "(";
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    out += (i ? ", " : "") + short_num(v(i));
    const std::size_t u = static_cast<std::size_t>(i);
    if (u < units.size() && !units[u].empty()) out += " " + units[u];
  }
  return out + ")";
}

std::string matrix_text(const Eigen::MatrixXd& m) {
  if (m.size() == 0) return "—";
  const Eigen::MatrixXd off = m - Eigen::MatrixXd(m.diagonal().asDiagonal());
  if ((off.array() == 0.0).all()) {
    std::string out = "diag(";
    for (Eigen::Index i = 0; i < m.rows(); ++i) out += (i ? ", " : "") + short_num(m(i, i));
    return out + ")";
  }
  std::string out = "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += r ? "; " : "";
    for (Eigen::Index c = 0; c < m.cols(); ++c) out += (c ? ", " : "") + short_num(m(r, c));
  }
  return out + "]";
}

std::string plain_vector(const Eigen::VectorXd& v) { return v.size() ? vector_text(v, {}) : "—"; }

// ---- units of a model -------------------------------------------------------------------------

std::string unit_of(const std::vector<CsvColumn>& cols, const std::string& name) {
  for (const CsvColumn& c : cols)
    if (c.name == name) return c.unit;
  return {};
}

std::vector<std::string> joint_units(const Model& model, const char* prefix) {
  const std::vector<CsvColumn> cols = csv_columns(model);
  std::vector<std::string> out;
  for (Eigen::Index i = 0; i < model.dof(); ++i)
    out.push_back(unit_of(cols, prefix + std::to_string(i + 1)));
  return out;
}

std::string upper(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return s;
}

std::string law_name(const LawSpec& spec) {
  const std::string kind = upper(std::string(to_string(spec.kind)));
  return spec.label == to_string(spec.kind) ? kind : spec.label + " (" + kind + ")";
}

// ---- experiment sections ----------------------------------------------------------------------

std::string after_label(const ExperimentResult& e) {
  return "t ≥ " + short_num(e.scenario.sim.t_after) + " s";
}

std::string disturbance_text(const ActuatorDisturbance& d) {
  switch (d.kind) {
    case ActuatorDisturbance::Kind::none: return "none";
    case ActuatorDisturbance::Kind::constant:
      return "Q_a = Q (1 + " + short_num(d.amplitude) + " d), d = " + short_num(d.constant);
    case ActuatorDisturbance::Kind::uniform:
      return "Q_a = Q (1 + " + short_num(d.amplitude) + " d), d ~ U[-1, 1] per step and joint";
  }
  return "unknown";
}

std::string phase_text(const PhaseParams& p) {
  if (p.kind == PhaseParams::Kind::constant) return "w = " + short_num(p.w) + " rad/s";
  return "w(t) = " + short_num(p.w_final) + " - (" + short_num(p.w_final) + " - " + short_num(p.w) +
         ") exp(-t / " + short_num(p.tau) + " s) rad/s, " +
         (p.reading == PhaseParams::Reading::integrated ? "phase = integral of w"
                                                        : "phase = w(t) t");
}

std::string trajectory_text(const TrajectorySpec& t) {
  const std::string kind =
      t.kind == TrajectorySpec::Kind::perturbed_circle ? "perturbed circle (eq 11.24)"
      : t.kind == TrajectorySpec::Kind::ellipse        ? "ellipse (eq 11.25)"
                                                       : "Cartesian circle, orientation held "
                                                         "(not in the chapter)";
  return kind + ", " + phase_text(t.phase);
}

std::vector<Inline> settings_items(const ExperimentResult& e) {
  const Scenario& sc = e.scenario;
  const SimConfig& sim = sc.sim;
  const std::string source = sc.source.empty() ? "(built in code)" : sc.source.string();
  std::string noise = "rate noise σ = " + short_num(sim.noise.qdot_relative) +
                      " (relative), position noise σ = " + short_num(sim.noise.q_absolute);
  std::string saturation = sim.saturation.limit.size()
                               ? vector_text(sim.saturation.limit, joint_units(*e.model, "Q_a"))
                               : "none";
  return {
      {text("Scenario: "), code(source), text(", seed "), code(std::to_string(sim.seed))},
      {text("Robot: "), code(std::string(e.model->name())),
       text(", " + std::to_string(e.model->dof()) + " joints, " +
            std::to_string(e.model->task_dim()) + " task axes")},
      {text("Initial state: q0 = " + vector_text(sc.q0, joint_units(*e.model, "q")) +
            ", qdot0 = " + vector_text(sc.qdot0, joint_units(*e.model, "qdot")))},
      {text("Desired path: " + trajectory_text(sc.trajectory))},
      {text("Simulation: dt = " + short_num(sim.dt) + " s, duration " + short_num(sim.duration) +
            " s, " + std::to_string(sim.substeps) +
            (sc.plant == PlantKind::mujoco ? " MuJoCo RK4 step(s) (mj_step) per period"
                                            : " RK4 step(s) per period") +
            "; after the transient: " + after_label(e) +
            "; divergence at an error of " + short_num(sim.divergence_error) + " m")},
      {text("Actuator: disturbance " + disturbance_text(sim.disturbance) + "; saturation " +
            saturation)},
      {text("Sensor: " + noise)},
  };
}

Table parameter_table(const ExperimentResult& e) {
  Table t;
  t.header = {"Law", "Kp", "Kd", "e_max", "edot_max", "r", "s", "Kt filter"};
  for (const LawRun& run : e.runs) {
    const LawSpec& p = run.spec;
    const bool mtj = p.kind == LawKind::mtj, tmtj = p.kind == LawKind::tmtj;
    const std::string filter = !tmtj      ? "—"
                               : p.filter ? "Butterworth, " + short_num(p.cutoff_hz) + " Hz"
                                          : "off";
    t.rows.push_back({{text(law_name(p))},
                      {text(matrix_text(p.kp))},
                      {text(matrix_text(p.kd))},
                      {text(mtj ? plain_vector(p.e_max) : "—")},
                      {text(mtj ? plain_vector(p.edot_max) : "—")},
                      {text(tmtj ? short_num(p.r) : "—")},
                      {text(tmtj ? short_num(p.s) : "—")},
                      {text(filter)}});
  }
  // Gravity compensation / null-space posture (not in the chapter): a column only when used.
  const bool any_terms = std::any_of(e.runs.begin(), e.runs.end(), [](const LawRun& r) {
    return r.spec.joint_terms.gravity_compensation || r.spec.joint_terms.has_posture();
  });
  if (any_terms) {
    t.header.push_back("Joint-space terms");
    for (std::size_t i = 0; i < e.runs.size(); ++i) {
      const JointTerms& jt = e.runs[i].spec.joint_terms;
      std::string terms;
      if (jt.gravity_compensation) terms = "gravity compensation";
      if (jt.has_posture())
        terms += std::string(terms.empty() ? "" : ", ") + "posture Kp_null " +
                 plain_vector(jt.posture_kp) + ", Kd_null " + plain_vector(jt.posture_kd);
      t.rows[i].push_back({text(terms.empty() ? "—" : terms)});
    }
  }
  return t;
}

std::string divergence_text(const LawRun& run) {
  if (!run.result.diverged) return "no";
  return "at t = " + short_num(run.result.diverged_time) + " s (" +
         std::string(to_string(run.result.reason)) + ")";
}

/// One header per joint: `what` with "#" replaced by the joint's number.
void add_per_joint_headers(Table& t, const Model& model, const std::string& what) {
  const std::vector<std::string> units = joint_units(model, "Q_a");
  for (Eigen::Index i = 0; i < model.dof(); ++i) {
    std::string name = what;
    name.replace(name.find('#'), 1, std::to_string(i + 1));
    t.header.push_back(name + " [" + units[static_cast<std::size_t>(i)] + "]");
    t.numeric.push_back(true);
  }
}

Table metrics_table_of(const ExperimentResult& e) {
  const Model& model = *e.model;
  const std::string after = after_label(e);
  Table t;
  t.header = {"Law", "RMS error [m]", "max error [m]", "RMS error, " + after + " [m]",
              "max error, " + after + " [m]"};
  t.numeric = {false, true, true, true, true};
  add_per_joint_headers(t, model, "peak |Q_a#|");
  t.header.push_back("energy [J]");
  t.numeric.push_back(true);
  add_per_joint_headers(t, model, "torque variation Q_a#");
  for (const std::string& axis : model.task_names()) {
    t.header.push_back("mean Kt_" + axis + ", " + after + " [-]");
    t.numeric.push_back(true);
  }
  t.header.push_back("diverged");
  t.numeric.push_back(false);
  for (const LawRun& run : e.runs) {
    const Metrics& m = run.metrics;
    std::vector<Inline> row = {{text(law_name(run.spec))},
                               {text(si(m.rms_error))},
                               {text(si(m.max_error))},
                               {text(si(m.rms_error_after))},
                               {text(si(m.max_error_after))}};
    for (Eigen::Index i = 0; i < m.peak_torque.size(); ++i)
      row.push_back({text(si(m.peak_torque(i)))});
    row.push_back({text(si(m.energy))});
    for (Eigen::Index i = 0; i < m.torque_variation.size(); ++i)
      row.push_back({text(si(m.torque_variation(i)))});
    for (Eigen::Index a = 0; a < m.mean_kt_after.size(); ++a)
      row.push_back({text(si(m.mean_kt_after(a)))});
    row.push_back({text(divergence_text(run))});
    t.rows.push_back(std::move(row));
  }
  return t;
}

std::string rows_caption(const ExperimentResult& e, bool kt_only) {
  std::string out;
  char letter = 'a';
  for (const LawRun& run : e.runs) {
    if (kt_only && run.spec.kind != LawKind::mtj && run.spec.kind != LawKind::tmtj) continue;
    out += std::string(out.empty() ? "" : ", ") + letter++ + ") " + law_name(run.spec);
  }
  return out;
}

void add_figures(Document& doc, const ExperimentResult& e) {
  const std::string& id = e.scenario.id;
  doc.push_back(image(id + "/figure.svg", id + ": joint torques and end-effector errors"));
  doc.push_back(paragraph({strong("Figure."),
                           text(" (Left) applied joint torques and (right) end-effector errors: " +
                                rows_caption(e, false) + ". PNG: "),
                           link(id + "/figure.png", id + "/figure.png")}));
  if (!has_kt_figure(e)) return;
  doc.push_back(image(id + "/kt.svg", id + ": switching gains"));
  doc.push_back(paragraph(
      {strong("Figure."),
       text(" Switching gains Kt of every task axis: " + rows_caption(e, true) + ". PNG: "),
       link(id + "/kt.png", id + "/kt.png")}));
}

void add_run_notes(Document& doc, const ExperimentResult& e) {
  std::vector<Inline> notes;
  for (const LawRun& run : e.runs) {
    if (run.result.law_faults > 0)
      notes.push_back({text(law_name(run.spec) + ": " + std::to_string(run.result.law_faults) +
                            " samples where the law reported a fault (status not ok)")});
    if (run.result.diverged)
      notes.push_back({text(law_name(run.spec) + " diverged " + divergence_text(run) +
                            "; its metrics cover the " + std::to_string(run.metrics.samples) +
                            " samples logged")});
  }
  if (!notes.empty()) doc.push_back(list(std::move(notes)));
}

void add_experiment(Document& doc, const ExperimentResult& e, const ReportOptions& options) {
  const Scenario& sc = e.scenario;
  doc.push_back(heading(2, {code(sc.id), text(sc.title.empty() ? "" : ": " + sc.title)}, sc.id));
  if (!sc.description.empty()) doc.push_back(paragraph({text(sc.description)}));
  doc.push_back(list(settings_items(e)));
  doc.push_back(paragraph({strong("Law parameters.")}));
  doc.push_back(table(parameter_table(e)));
  doc.push_back(paragraph(
      {strong("Metrics."), text(" Error = end-effector position-error norm; torques are the "
                                "applied ones (N for a prismatic joint); SI units.")}));
  doc.push_back(table(metrics_table_of(e)));
  add_run_notes(doc, e);
  if (options.figures) add_figures(doc, e);
}

// ---- claims -----------------------------------------------------------------------------------

Span verdict_span(Verdict v) {
  std::string name(to_string(v));
  std::string shown = name;
  std::replace(shown.begin(), shown.end(), '_', ' ');
  return {Span::Kind::verdict, shown, name};
}

std::string numbers_text(const SubCheck& c) {
  std::string out;
  for (const ClaimNumber& n : c.numbers)
    out += (out.empty() ? "" : "; ") + n.name + " = " + with_unit(n.value, n.unit);
  return out.empty() ? "—" : out;
}

Table claim_table(const ClaimCheck& claim) {
  Table t;
  t.header = {"Check", "What", "Experiment", "Criterion", "Numbers", "Outcome"};
  for (const SubCheck& c : claim.checks) {
    std::string outcome(to_string(c.outcome));
    std::replace(outcome.begin(), outcome.end(), '_', ' ');
    if (!c.note.empty()) outcome += " (" + c.note + ")";
    t.rows.push_back({{text(c.id)},
                      {text(c.what)},
                      {code(c.experiment)},
                      {code(c.criterion)},
                      {text(numbers_text(c))},
                      {text(outcome)}});
  }
  return t;
}

std::vector<Inline> threshold_items() {
  namespace th = claim_thresholds;
  return {
      {text("\"almost X\" (a, d): within a factor " + short_num(th::kAlmostFactor) +
            " of X both ways; \"almost twice\" = [" + short_num(th::kTwice / th::kAlmostFactor) +
            ", " + short_num(th::kTwice * th::kAlmostFactor) + "]")},
      {text("\"comparable\", \"similar\" (b, c): within a factor " +
            short_num(th::kComparableFactor))},
      {text("\"approximately the same\" energy (a): within " +
            short_num(100.0 * th::kEnergyRelativeTolerance) + " % of MTJ's")},
      {text("\"more fluctuating\" torques (a): total variation ratio TMTJ / MTJ > " +
            short_num(th::kMoreFluctuationRatio))},
      {text("\"keep the errors falling\" (b): not diverged and the max error for " +
            std::string("t ≥ t_after at most ") + short_num(th::kFallingFraction) +
            " × the max error of the run")},
      {text("Errors are compared through the RMS position error for t ≥ t_after; a "
            "sub-check whose runs diverged fails.")},
  };
}

void add_claims(Document& doc, const std::vector<ClaimCheck>& claims) {
  doc.push_back(heading(2, {text("The chapter's claims")}, "claims"));
  doc.push_back(paragraph(
      {text("Each claim of section 11.3 is checked on the runs above. Verdicts are computed: "
            "reproduced = every sub-check passed; partially = some passed (the others are "
            "named); not reproduced = none passed; not evaluated = its experiments are "
            "missing. The chapter's words are read as:")}));
  doc.push_back(list(threshold_items()));
  for (const ClaimCheck& claim : claims) {
    doc.push_back(heading(
        3, {text("(" + claim.id + ") " + claim.figures + ": "), verdict_span(claim.verdict)},
        "claim-" + claim.id));
    doc.push_back(quote({text(claim.statement)}));
    doc.push_back(table(claim_table(claim)));
    doc.push_back(paragraph({strong("Verdict:"), text(" " + claim.summary)}));
  }
}

/// What a summary adds to its verdict: " — failed a1, a2" for "partially: failed a1, a2".
std::string summary_details(const std::string& summary) {
  const std::size_t colon = summary.find(": ");
  return colon == std::string::npos ? "" : " — " + summary.substr(colon + 2);
}

Table claims_overview(const std::vector<ClaimCheck>& claims) {
  Table t;
  t.header = {"Claim", "Figures", "Verdict"};
  for (const ClaimCheck& c : claims)
    t.rows.push_back({{link("(" + c.id + ")", "#claim-" + c.id)},
                      {text(c.figures)},
                      {verdict_span(c.verdict), text(summary_details(c.summary))}});
  return t;
}

// ---- readings ---------------------------------------------------------------------------------

std::vector<Inline> reading_items() {
  return {
      {text("The control command of the previous step that MTJ and TMTJ store is the task-space "
            "command F: F_t = Kp e + Kd ė + Kt F_{t−dt}, Q = Jᵀ F_t, F = 0 before the first "
            "step (TJ: Kt = 0). Under a disturbance the law stores its own undisturbed F.")},
      {text("MTJ: Kt,ii = exp(−(|e_i| / e_max,i + |ė_i| / ė_max,i)) (eq 11.11). TMTJ: "
            "Kt,ii = exp(−|(Kp e + Kd ė)_i / (r F_prev,i)|^s), 0 when F_prev,i = 0 (eq 11.13), "
            "then low-pass filtered per axis (2nd-order Butterworth, bilinear transform with "
            "pre-warping, cutoff as in the parameter tables, eq 11.23) and clipped to [0, 1].")},
      {text("The command is computed at the start of each control period and held (zero-order "
            "hold) while the plant is integrated with classical 4th-order Runge-Kutta; samples "
            "at t_k = k dt, the final state included.")},
      {text("Energy = ∫ Σ|Q_a,i q̇_i| dt with the applied torque, integrated with the state "
            "(an extra RK4 state), not summed at the samples.")},
      {text("Error = the end-effector position-error norm (the mobile base's angle is not part "
            "of it); \"after the transient\" = t ≥ t_after of each experiment.")},
      {text("Disturbance \"input torques perturbed by 20 %\": Q_a = Q (1 + a d), d constant or "
            "uniform in [−1, 1] per step and joint. Noise \"1 % of the signal\": "
            "q̇_measured = q̇ (1 + σ n), n ~ N(0, 1) per step and joint. Every random stream "
            "is seeded by the scenario's seed.")},
      {text("The mobile base's initial state is the project's own (the chapter's is garbled): "
            "each experiment lists its q0 and qdot0.")},
      {text("Increasing frequency (eq 11.26): the desired path follows the phase ∫ w dt (or "
            "w(t) t; each experiment says which).")},
  };
}

void add_readings(Document& doc, const ReportOptions& options) {
  doc.push_back(heading(2, {text("Readings of the chapter")}, "readings"));
  doc.push_back(paragraph({text("The chapter leaves some points open or states them "
                                "inconsistently; the project's readings are in "),
                           link(options.interpretations_link, options.interpretations_link),
                           text(". Those that shape the numbers above:")}));
  doc.push_back(list(reading_items()));
}

// ---- the document -----------------------------------------------------------------------------

constexpr const char* kTitle = "tmtj: the experiments of the TMTJ chapter (section 11.3)";

Inline produced_by(std::string_view version, const ReportOptions& options) {
  Inline out = {text("Produced by "), strong("tmtj " + std::string(version))};
  if (!options.command.empty()) out.insert(out.end(), {text(" with "), code(options.command)});
  out.push_back(
      text(". Each experiment was simulated from its scenario with the seed shown; "
           "every number here is computed from the runs. The same numbers are in "));
  out.insert(out.end(),
             {link("summary.json", "summary.json"), text("; each run's time series is in "),
              code("<id>/<law>.csv"), text(".")});
  return out;
}

Document build_document(std::span<const ExperimentResult> experiments,
                        const std::vector<ClaimCheck>& claims, std::string_view version,
                        const ReportOptions& options) {
  Document doc;
  doc.push_back(heading(1, {text(kTitle)}));
  doc.push_back(paragraph(produced_by(version, options)));
  if (!claims.empty()) doc.push_back(table(claims_overview(claims)));
  std::vector<Inline> contents;
  for (const ExperimentResult& e : experiments)
    contents.push_back({link(e.scenario.id, "#" + e.scenario.id),
                        text(e.scenario.title.empty() ? "" : ": " + e.scenario.title)});
  if (!contents.empty()) doc.push_back(list(std::move(contents)));
  for (const ExperimentResult& e : experiments) add_experiment(doc, e, options);
  if (!claims.empty()) add_claims(doc, claims);
  add_readings(doc, options);
  return doc;
}

}  // namespace

std::string report_markdown(std::span<const ExperimentResult> experiments,
                            const std::vector<ClaimCheck>& claims, std::string_view tool_version,
                            const ReportOptions& options) {
  return render_markdown(build_document(experiments, claims, tool_version, options));
}

std::string report_html(std::span<const ExperimentResult> experiments,
                        const std::vector<ClaimCheck>& claims, std::string_view tool_version,
                        const ReportOptions& options) {
  return render_html(build_document(experiments, claims, tool_version, options), kTitle);
}

void write_report(const std::filesystem::path& dir, std::span<const ExperimentResult> experiments,
                  const std::vector<ClaimCheck>& claims, std::string_view tool_version,
                  const ReportOptions& options) {
  write_text_file(dir / "report.md", report_markdown(experiments, claims, tool_version, options));
  write_text_file(dir / "index.html", report_html(experiments, claims, tool_version, options));
}

}  // namespace tmtj

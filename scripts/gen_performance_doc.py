#!/usr/bin/env python3
"""Turns the JSON of tmtj_bench (Google Benchmark, aggregates of repetitions) into
docs/performance.md: machine, compiler and flags, the targets of issue 4 with pass/fail,
the law, full-step, closed-loop, batch and tail-latency tables, MB / TMTJ ratios per N
beside the ratio of their operation counts, and each figure against the arithmetic it does
at the measured core clock.

Usage: gen_performance_doc.py OUT.md BENCH.json [MORE.json ...] [--notes NOTES.md]
                              [--command-json HYPERFINE.json]
(NOTES.md, hand-written analysis, is appended after the generated tables; HYPERFINE.json,
hyperfine's --export-json of the whole `tmtj reproduce --no-plots`, adds its table.)
Standard library only. Medians of the repetitions are reported; the spread is the
coefficient of variation (stddev / mean) over the repetitions.
"""

import json
import sys
from datetime import datetime, timezone

# Zen 5 / any core with 2 FMA + 2 FADD pipes: 4 floating-point instructions per cycle.
SCALAR_FP_PER_CYCLE = 4


def load(paths):
    context, rows = {}, {}
    for path in paths:
        with open(path, encoding="utf-8") as f:
            data = json.load(f)
        if not context:
            context = data.get("context", {})
        for b in data.get("benchmarks", []):
            if b.get("run_type") != "aggregate":
                continue
            name = b.get("run_name", b["name"])
            rows.setdefault(name, {})[b.get("aggregate_name", "")] = b
    return context, rows


def unit_ns(b, key):
    scale = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}[b.get("time_unit", "ns")]
    return b[key] * scale


class Rows:
    def __init__(self, rows):
        self.rows = rows

    def key(self, name):
        # Benchmarks timed with UseRealTime() carry a "/real_time" suffix in their run name.
        # Benchmarks run with Iterations(1) carry "/iterations:1".
        if name not in self.rows:
            for suffix in ("/real_time", "/iterations:1"):
                if name + suffix in self.rows:
                    return name + suffix
        return name

    def has(self, name):
        name = self.key(name)
        return name in self.rows and "median" in self.rows[name]

    def med(self, name, key="cpu_time"):
        b = self.rows[self.key(name)]["median"]
        if key in ("cpu_time", "real_time"):
            return unit_ns(b, key)
        return b.get(key)

    def cv(self, name, key="cpu_time"):
        r = self.rows[self.key(name)]
        if "cv" in r and key in r["cv"]:
            return r["cv"][key]
        if "mean" in r and "stddev" in r:
            mean = r["mean"].get(key, 0.0)
            sd = r["stddev"].get(key, 0.0)
            return sd / mean if mean else 0.0
        return 0.0

    def reps(self, name):
        b = self.rows[self.key(name)]["median"]
        return b.get("repetitions", 0)


def fmt_ns(v):
    if v is None:
        return "-"
    if v >= 1e6:
        return f"{v / 1e6:.2f} ms"
    if v >= 1e4:
        return f"{v / 1e3:.1f} us"
    if v >= 100:
        return f"{v:.0f} ns"
    return f"{v:.1f} ns"


def pct(v):
    return f"{100 * v:.0f} %"


COMMAND_JSON = None


def command_section(w):
    """The whole command, timed by hyperfine (wall time over repeated runs)."""
    with open(COMMAND_JSON, encoding="utf-8") as f:
        data = json.load(f)
    w("## The whole command: `tmtj reproduce --no-plots`")
    w("")
    w("28 simulations (20 s each), 28 CSVs (2001 rows x 24-28 columns, every number in its")
    w("shortest round-trip form: about 24 MB of text), summary.json, report.md and index.html,")
    w("written to a staging folder and renamed: the process from start to exit, timed by")
    w("hyperfine (wall time; median and spread over its runs). Issue 3 asks for well under 50 ms.")
    w("")
    w("| command | median | mean +- sd | min | max | runs |")
    w("| --- | --- | --- | --- | --- | --- |")
    for r in data.get("results", []):
        cmd = r["command"]
        label = "-j 1 (one thread)" if " -j 1 " in cmd else ("-j 2 (two threads)" if " -j 2 " in cmd else cmd)
        w(f"| `reproduce --no-plots {label}` | {r['median'] * 1e3:.0f} ms | {r['mean'] * 1e3:.0f} +- "
          f"{r['stddev'] * 1e3:.0f} ms | {r['min'] * 1e3:.0f} ms | {r['max'] * 1e3:.0f} ms | "
          f"{len(r.get('times', []))} |")
    w("")


def measured_when(paths):
    """The benchmark runs' own start times (Google Benchmark's context.date), in UTC."""
    stamps = []
    for p in paths:
        with open(p, encoding="utf-8") as f:
            date = json.load(f).get("context", {}).get("date")
        if date:
            stamps.append(datetime.fromisoformat(date).astimezone(timezone.utc))
    if not stamps:
        return "at an unrecorded time"
    first, last = min(stamps), max(stamps)
    text = first.strftime("%Y-%m-%d %H:%M")
    if last.strftime("%H:%M") != first.strftime("%H:%M"):
        text += "-" + last.strftime("%H:%M")
    return text + " UTC"


def main(argv):
    if len(argv) < 3:
        print(__doc__, file=sys.stderr)
        return 2
    out_path, paths = argv[1], argv[2:]
    context, raw = load(paths)
    R = Rows(raw)
    ghz = R.med("clock/core", "core_ghz") if R.has("clock/core") else None
    if ghz and ghz > 1e6:  # reported in Hz rather than GHz
        ghz /= 1e9
    tsc = R.med("clock/core", "tsc_ghz") if R.has("clock/core") else None
    lines = []
    w = lines.append

    w("# Performance")
    w("")
    w("Generated by `scripts/bench.sh` from the JSON of `tmtj_bench` (bench/, Google")
    w("Benchmark). Measured " + measured_when(paths) + " (the runs' own time stamps), written")
    w(datetime.now(timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
      + ". Do not edit by hand: rerun the script.")
    w("")
    w("## Machine, compiler, flags")
    w("")
    w("| | |")
    w("| --- | --- |")
    w(f"| CPU | {context.get('tmtj_cpu_model', '?')}, {context.get('num_cpus', '?')} cores "
      f"(hardware threads: {context.get('tmtj_hardware_threads', '?')}) |")
    if ghz:
        w(f"| core clock | {ghz:.2f} GHz measured (a chain of dependent integer adds, 1 cycle each; "
          f"`clock/core`); time-stamp counter {tsc:.3f} GHz; the kernel reports "
          f"{context.get('mhz_per_cpu', '?')} MHz |")
    caches = context.get("caches", [])
    if caches:
        w("| caches | " + ", ".join(f"L{c['level']} {c['type'].lower()} {c['size'] // 1024} KiB"
                                   + (f" (shared by {c['num_sharing']})" if c.get('num_sharing', 0) > 1 else "")
                                   for c in caches) + " |")
    w(f"| compiler | {context.get('tmtj_compiler', '?')} |")
    w(f"| build | {context.get('tmtj_build_type', '?')}, `{context.get('tmtj_cxx_flags', '?')}` "
      "(CMake preset `bench`) |")
    w(f"| Eigen | {context.get('tmtj_eigen', '?')} |")
    w(f"| Google Benchmark | {context.get('library_version', '1.7')} (Debian package; it prints "
      "\"library was built as DEBUG\": that is the library's own build, not ours) |")
    w(f"| load average at start | {', '.join(f'{x:.2f}' for x in context.get('load_avg', []))} |")
    w(f"| how run | {context.get('tmtj_run_mode', 'plain')} |")
    w("")
    w("Every figure is the **median** of the repetitions (count in each table); `cv` is the")
    w("coefficient of variation over them. Times are CPU time of the benchmark thread (the")
    w("batch: wall time). The machine is a 2-core VM shared with other engineers' builds while")
    w("these were taken: CPU time excludes the time the thread was preempted, not the caches")
    w("it found cold after. See \"Noise\" at the end.")
    w("")

    # ------------------------------------------------------------------------------------
    targets = []

    def target_row(what, name, key, limit, better, unit):
        if not R.has(name):
            targets.append((what, "not run", fmt_limit(limit, unit, better), "-"))
            return
        if key == "time":
            v = R.med(name, "cpu_time" if not name.startswith("batch/") else "real_time")
        else:
            v = R.med(name, key)
        ok = v <= limit if better == "le" else v >= limit
        targets.append((what, fmt_val(v, unit), fmt_limit(limit, unit, better), "pass" if ok else "**fail**"))

    def fmt_val(v, unit):
        if unit == "ns":
            return fmt_ns(v)
        if unit == "steps/s":
            return f"{v / 1e6:.2f} M steps/s"
        if unit == "ms":
            return f"{v / 1e6:.2f} ms"
        return str(v)

    def fmt_limit(v, unit, better):
        sign = "<=" if better == "le" else ">="
        if unit == "ns":
            return f"{sign} {v:g} ns"
        if unit == "steps/s":
            return f"{sign} {v / 1e6:g} M steps/s"
        if unit == "ms":
            return f"{sign} {v / 1e6:g} ms"
        return f"{sign} {v}"

    target_row("TJ law step, N = 2 (fixed-size)", "law/tj/fixed/2", "time", 8, "le", "ns")
    target_row("TJ law step, N = 7", "law/tj/fixed/7", "time", 25, "le", "ns")
    target_row("MTJ law step, N = 2", "law/mtj/fixed/2", "time", 25, "le", "ns")
    target_row("MTJ law step, N = 7", "law/mtj/fixed/7", "time", 60, "le", "ns")
    target_row("TMTJ law step (exp, power, filter), N = 2", "law/tmtj/fixed/2", "time", 25, "le", "ns")
    target_row("TMTJ law step, N = 7", "law/tmtj/fixed/7", "time", 60, "le", "ns")
    target_row("Full fixed-base TMTJ step incl. kinematics", "fullstep/fixed_base/tmtj", "time", 80, "le", "ns")
    target_row("Closed loop, fixed base, TMTJ, RK4, one core (library Simulation)",
               "closedloop/fixed_base/tmtj", "steps_per_s", 4e6, "ge", "steps/s")
    target_row("The 28 paper simulations (20 s each), one thread", "batch/paper28/threads:1", "time",
               15e6, "le", "ms")
    w("## Targets (issue 4)")
    w("")
    w("| target | measured (median) | limit | result |")
    w("| --- | --- | --- | --- |")
    for t in targets:
        w(f"| {t[0]} | {t[1]} | {t[2]} | {t[3]} |")
    w("| MB forms Hhat, Chat with factorisations, no explicit inverse | PartialPivLU of J once per step, "
      "every J^-1 / J^-T a pair of triangular solves and a permutation (LuSolver, lu_solver.hpp) | - | pass |")
    w("| Real-time: p99 and max over 10^6 steps reported | see \"Tail latency\" | - | reported |")
    w("")
    w("Why a target is missed, when it is: see \"Where the time goes\" below.")
    w("")

    # ------------------------------------------------------------------------------------
    laws = [("tj", "TJ"), ("mtj", "MTJ"), ("tmtj", "TMTJ"), ("mb", "MB task space"),
            ("mb_joint", "MB joint space")]
    ns = [2, 3, 6, 7]
    w("## Law step given e, edot, J (and MB's H, C, Jdot qdot, xddot_des)")
    w("")
    w("`law/<law>/<fixed|dynamic>/<N>`: one `update()` per iteration, cycling through 64 random")
    w("inputs (J = 2 I + 0.3 U(-1, 1): well conditioned; H = A A^T + N I), the chapter's diagonal")
    w("gains, TMTJ with r = s = 1.5 and the 5 Hz Butterworth filter. Consecutive steps of one")
    w("controller depend on each other through F_prev (MTJ, TMTJ), as in a real loop.")
    w("")
    for sizing in ("fixed", "dynamic"):
        w(f"### {sizing}-size types, ns per step (median; cv)")
        w("")
        w("| law | " + " | ".join(f"N = {n}" for n in ns) + " |")
        w("| --- |" + " --- |" * len(ns))
        for key, label in laws:
            cells = []
            for n in ns:
                name = f"law/{key}/{sizing}/{n}"
                cells.append(f"{fmt_ns(R.med(name))} ({pct(R.cv(name))})" if R.has(name) else "-")
            w(f"| {label} | " + " | ".join(cells) + " |")
        w("")
    reps = R.reps("law/tj/fixed/2") if R.has("law/tj/fixed/2") else "?"
    w(f"Repetitions: {reps}.")
    w("")

    # ratios
    w("### MB / TMTJ per N: measured time against counted operations")
    w("")
    w("flops = the law's own arithmetic from the op-count formulas (docs/op-counts.md: mul +")
    w("add + div + transcendental calls, diagonal gains; MB without its data-dependent rcond()")
    w("estimate, which adds roughly another 20-40 %).")
    w("")
    w("| N | sizing | TMTJ ns | MB ns | MB / TMTJ time | TMTJ flops | MB flops | MB / TMTJ flops | "
      "MB joint / TMTJ time | MB joint / TMTJ flops |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |")
    for sizing in ("fixed", "dynamic"):
        for n in ns:
            t, m, j = (f"law/tmtj/{sizing}/{n}", f"law/mb/{sizing}/{n}", f"law/mb_joint/{sizing}/{n}")
            if not (R.has(t) and R.has(m) and R.has(j)):
                continue
            tf, mf, jf = R.med(t, "flops"), R.med(m, "flops"), R.med(j, "flops")
            w(f"| {n} | {sizing} | {fmt_ns(R.med(t))} | {fmt_ns(R.med(m))} | {R.med(m) / R.med(t):.1f} | "
              f"{tf:.0f} | {mf:.0f} | {mf / tf:.1f} | {R.med(j) / R.med(t):.1f} | {jf / tf:.1f} |")
    w("")

    # against the arithmetic
    if ghz:
        w("### Against the arithmetic, at the measured core clock")
        w("")
        w(f"cycles = ns x {ghz:.2f} GHz. `flops` = the law's arithmetic + the guards' (finiteness")
        w(f"checks). `flop bound` = flops / {SCALAR_FP_PER_CYCLE} per cycle: every operation on its own FP pipe, no")
        w("vector lanes used (the vector peak, 8 doubles per instruction, would be 8x lower still); a")
        w("transcendental call counts as one flop here although glibc's exp is some 20-40")
        w("instructions. `x bound` = cycles / flop bound: how far the step is from issuing one FP")
        w("operation per pipe per cycle.")
        w("")
        w("| step | cycles | flops (law + guards) | flops / cycle | flop bound (cycles) | x bound |")
        w("| --- | --- | --- | --- | --- | --- |")
        for key, label in laws:
            for n in (2, 7):
                name = f"law/{key}/fixed/{n}"
                if not R.has(name):
                    continue
                cyc = R.med(name) * ghz
                fl = R.med(name, "flops") + R.med(name, "guard_flops")
                bound = fl / SCALAR_FP_PER_CYCLE
                w(f"| {label}, N = {n}, fixed | {cyc:.0f} | {fl:.0f} | {fl / cyc:.2f} | {bound:.0f} | {cyc / bound:.1f} |")
        w("")

    # latency vs throughput
    if any(R.has(f"law_x2/{k}/fixed/{n}") for k, _ in laws for n in (2, 7)):
        w("### One controller against two interleaved (dependency chain or throughput?)")
        w("")
        w("`law_x2/...`: two independent controllers stepped alternately; ns per step = iteration")
        w("time / 2. Much less than the single controller's time means the single step is bound")
        w("by its own chain of dependent operations (latency), not by the work (throughput).")
        w("")
        w("| law | N | one controller, ns/step | two interleaved, ns/step |")
        w("| --- | --- | --- | --- |")
        for key, label in laws:
            for n in (2, 7):
                x2 = f"law_x2/{key}/fixed/{n}"
                one = f"law/{key}/fixed/{n}"
                if R.has(x2) and R.has(one):
                    w(f"| {label} | {n} | {fmt_ns(R.med(one))} | {fmt_ns(R.med(x2) / 2)} |")
        w("")

    # the switching gains' exp
    if any(R.has(f"exp/chain/eigen/{m}") for m in (2, 7)):
        w("### The switching gains' exp: Eigen's against the laws' own")
        w("")
        w("`exp/<chain|pool>/<eigen|array_exp>/<M>`: exp of M lanes, ns per call. `eigen` is")
        w("Eigen's vectorised exp (a Pade form ending in a division); `array_exp` is what MTJ and")
        w("TMTJ call (include/tmtj/control/array_exp.hpp: glibc's libmvec where the build found")
        w("it). `chain` feeds each result into the next argument (latency: what TMTJ's chain")
        w("through F_prev pays); `pool` takes independent arguments (throughput: what MTJ pays).")
        w("")
        w("| M | chain, Eigen | chain, array_exp | pool, Eigen | pool, array_exp | libmvec |")
        w("| --- | --- | --- | --- | --- | --- |")
        for m in (2, 7):
            names = [f"exp/{k}/{v}/{m}" for k in ("chain", "pool") for v in ("eigen", "array_exp")]
            if all(R.has(n) for n in names):
                used = "yes" if R.med(f"exp/pool/array_exp/{m}", "libmvec") > 0.5 else "no"
                w(f"| {m} | " + " | ".join(fmt_ns(R.med(n)) for n in names) + f" | {used} |")
        w("")

    # ------------------------------------------------------------------------------------
    w("## Full step on the chapter's robots")
    w("")
    w("`fullstep/<robot>/<law>`: x(q) and J(q) from the closed-form functions (namespace")
    w("planar_arm / mobile_arm, fixed-size: `kinematics()`, one set of sines and cosines),")
    w("e = x_des - x, edot = xdot_des - J qdot, the law; MB also H(q), C(q, qdot), Jdot qdot")
    w("(`all_terms()`, the same sines and cosines). `.../interface`: the same through the `Model`")
    w("interface (virtual calls, run-time-sized `ModelData`; MB through `Model::all_terms`) and")
    w("the run-time-sized `Controller`, which is what the simulator runs.")
    w("")
    w("| robot | TJ | MTJ | TMTJ | MB task space | MB joint space | TMTJ via interface | MB via interface |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for robot, label in (("fixed_base", "fixed base (N = M = 2)"), ("mobile_base", "mobile base (N = M = 3)")):
        cells = []
        for key in ("tj", "mtj", "tmtj", "mb", "mb_joint", "tmtj/interface", "mb/interface"):
            name = f"fullstep/{robot}/{key}"
            cells.append(f"{fmt_ns(R.med(name))} ({pct(R.cv(name))})" if R.has(name) else "-")
        w(f"| {label} | " + " | ".join(cells) + " |")
    w("")

    # ------------------------------------------------------------------------------------
    w("## Closed loop")
    w("")
    w("`closedloop/<robot>/<law>`: the library's `Simulation` stepped through a whole 20 s run")
    w("(2001 control steps at dt = 10 ms, one RK4 step per period, the log written every")
    w("step; construction not timed). `closedloop_ref/...`: the same loop's arithmetic alone,")
    w("written in the benchmark: PlanarArm's own kinematics and forward dynamics (called on the")
    w("concrete class), TmtjLaw<2, 2> itself, the same RK4 and trajectory; no log, no noise or")
    w("disturbance branches, no run-time sizes. The gap to `closedloop/fixed_base/tmtj` is what")
    w("the `Simulation`'s bookkeeping costs.")
    w("")
    w("| robot | law | control steps / s (median) | us per 20 s run | cv |")
    w("| --- | --- | --- | --- | --- |")
    for robot in ("fixed_base", "mobile_base"):
        for key in ("tj", "mtj", "tmtj", "mb"):
            name = f"closedloop/{robot}/{key}"
            if R.has(name):
                w(f"| {robot} | {key} | {R.med(name, 'steps_per_s') / 1e6:.2f} M | "
                  f"{R.med(name) / 1e3:.0f} | {pct(R.cv(name))} |")
    name = "closedloop_ref/fixed_base/tmtj"
    if R.has(name):
        w(f"| fixed_base | tmtj, fixed-size reference loop | {R.med(name, 'steps_per_s') / 1e6:.2f} M | "
          f"{R.med(name) / 1e3:.0f} | {pct(R.cv(name))} |")
    w("")
    w("### Batches of independent runs over 1 and 2 threads")
    w("")
    w("`batch/paper28`: the 28 paper simulations (the 7 experiments of the interpretations file")
    w("x TJ, MTJ, TMTJ, MB; 20 s each; construction and the log included), pulled from one atomic")
    w("counter by T std::threads. Each thread hands its last run's log memory to its next run")
    w("(the `storage` argument of `Simulation`/`simulate`, a sweep's pattern), so a thread")
    w("allocates log memory only when the robot's size changes. `paper28_fresh_logs`: the same")
    w("28 with a new log allocated and freed by every run (what `simulate` does without")
    w("`storage`). `batch/many112`: 4 seeds x those 28 (with reuse). Wall time.")
    w("")
    w("| batch | 1 thread | 2 threads | scaling (t1 / t2) | cv (1 / 2 threads) |")
    w("| --- | --- | --- | --- | --- |")
    for b in ("paper28", "paper28_fresh_logs", "many112"):
        a1, a2 = f"batch/{b}/threads:1", f"batch/{b}/threads:2"
        if R.has(a1) and R.has(a2):
            t1, t2 = R.med(a1, "real_time"), R.med(a2, "real_time")
            w(f"| {b} | {t1 / 1e6:.2f} ms | {t2 / 1e6:.2f} ms | {t1 / t2:.2f} | "
              f"{pct(R.cv(a1, 'real_time'))} / {pct(R.cv(a2, 'real_time'))} |")
    w("")

    if COMMAND_JSON:
        command_section(w)

    # ------------------------------------------------------------------------------------
    if R.has("plant/planar_arm/rk4") or R.has("mujoco/panda/terms_tj"):
        w("## The MuJoCo backend (issue 5)")
        w("")
        w("bench/bench_mujoco.cpp. `mujoco/panda/terms_tj`: x and J of the 7-DoF Panda (6-D pose")
        w("task) from MuJoCo, what TJ, MTJ, TMTJ need; `terms_mb`: also Jdot qdot, H, C, in one")
        w("`all_terms()` pass (mj_kinematics, mj_comPos, mj_comVel once; as the Simulation asks),")
        w("`terms_mb_separate`: the same from kinematics(), jdot_qdot() and dynamics() in turn;")
        w("`tmtj_step`: terms + orientation error + TMTJ (N = 7, M = 6); `_gravity`: plus G(q).")
        w("MB needs a square J, so its MuJoCo-terms step (all_terms()) is measured on the 3-DoF")
        w("mobile arm, beside the same step with the closed-form terms. `plant/<robot>/<rk4|mujoco>`: one")
        w("control period of the plant (10 ms for the chapter's robots, 1 ms for the Panda): our")
        w("RK4 of the model's forward dynamics against MuJoCo's own mj_step RK4.")
        w("")
        w("| benchmark | median | cv |")
        w("| --- | --- | --- |")
        for name in ("mujoco/panda/terms_tj", "mujoco/panda/terms_mb",
                     "mujoco/panda/terms_mb_separate", "mujoco/panda/tmtj_step",
                     "mujoco/panda/tmtj_step_gravity", "mujoco/mobile_arm/mb_step",
                     "closedform/mobile_arm/mb_step"):
            if R.has(name):
                w(f"| `{name}` | {fmt_ns(R.med(name))} | {pct(R.cv(name))} |")
        w("")
        w("| robot | our RK4 plant, per period | MuJoCo plant, per period | MuJoCo / ours |")
        w("| --- | --- | --- | --- |")
        for robot in ("planar_arm", "mobile_arm", "panda"):
            a, b = f"plant/{robot}/rk4", f"plant/{robot}/mujoco"
            if R.has(a) and R.has(b):
                w(f"| {robot} | {fmt_ns(R.med(a))} | {fmt_ns(R.med(b))} | {R.med(b) / R.med(a):.1f} |")
        w("")
        if R.has("mujoco/panda/terms_mb") and R.has("mujoco/panda/tmtj_step"):
            w(f"On the Panda the model-based terms alone (`terms_mb`, {fmt_ns(R.med('mujoco/panda/terms_mb'))}) "
              f"cost {R.med('mujoco/panda/terms_mb') / R.med('mujoco/panda/tmtj_step'):.1f}x the whole TMTJ step "
              f"with its kinematics ({fmt_ns(R.med('mujoco/panda/tmtj_step'))}).")
            if R.has("mujoco/panda/terms_mb_separate"):
                w(f"The three separate calls take {fmt_ns(R.med('mujoco/panda/terms_mb_separate'))}, "
                  f"{R.med('mujoco/panda/terms_mb_separate') / R.med('mujoco/panda/terms_mb'):.2f}x "
                  f"the one pass.")
            w("")

    # ------------------------------------------------------------------------------------
    w("## Tail latency (real-time)")
    w("")
    w("`tail/<law>/<sizing>/<N>`: 10^6 consecutive steps, each timed on its own with the")
    w("time-stamp counter (lfence; rdtsc; step; lfence; rdtsc), the median cost of an empty pair")
    w("subtracted. Per-step latency, so the p50 here is a step's full latency and can exceed the")
    w("loop figure above, where consecutive steps overlap. The max includes whatever the OS did")
    w("during those 10^6 steps (interrupts, preemption by other processes on this shared VM).")
    w("")
    w("| law | sizing | N | p50 | p99 | p99.9 | max | timer cost |")
    w("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for key, label in laws:
        for sizing in ("fixed", "dynamic"):
            for n in (2, 7):
                name = f"tail/{key}/{sizing}/{n}"
                if R.has(name):
                    w(f"| {label} | {sizing} | {n} | {fmt_ns(R.med(name, 'p50_ns'))} | "
                      f"{fmt_ns(R.med(name, 'p99_ns'))} | {fmt_ns(R.med(name, 'p999_ns'))} | "
                      f"{fmt_ns(R.med(name, 'max_ns'))} | {fmt_ns(R.med(name, 'timer_ns'))} |")
    w("")

    return lines


def write(out_path, lines, notes_path):
    text = "\n".join(lines) + "\n"
    if notes_path:
        with open(notes_path, encoding="utf-8") as f:
            text += "\n" + f.read()
    with open(out_path, "w", encoding="utf-8") as f:
        f.write(text)


if __name__ == "__main__":
    args = sys.argv
    notes = None
    if "--notes" in args:
        i = args.index("--notes")
        notes = args[i + 1]
        args = args[:i] + args[i + 2:]
    if "--command-json" in args:
        i = args.index("--command-json")
        COMMAND_JSON = args[i + 1]
        args = args[:i] + args[i + 2:]
    if len(args) < 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    out = args[1]
    result = main(args)
    if isinstance(result, int):
        sys.exit(result)
    write(out, result, notes)

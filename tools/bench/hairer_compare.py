"""Adaptive-method benchmarks: physim's dopri5/dop853 against Hairer's codes as
SciPy ships them, and physim's dopri5 against Boost.Odeint.

1. Work per accuracy. The problems (a Kepler orbit with e = 0.9 and a softened
   20-body cluster) come from `adaptive_bench problems`, initial states to 17
   digits, so both sides start from the same bits. SciPy's
   `scipy.integrate.ode(f).set_integrator('dopri5' | 'dop853', rtol=tol, atol=tol,
   first_step=0, nsteps=...)` integrates each to the end time in one call; its
   statistics are IWORK(17..20) of Hairer's interface (nfcn, nstep, naccpt,
   nrejct), which SciPy leaves in `solver._integrator.iwork[16:20]` (SciPy 1.17
   ships a C translation of his codes; tools/bench/run_adaptive also runs this
   script under SciPy 1.16, the last release with his Fortran). The
   right-hand sides below evaluate the same formulas in the same order as
   adaptive_bench.cpp, so f agrees to the bit and any difference in the counts is
   a difference of the integrators. `adaptive_bench counts` gives physim's side,
   driven like Hairer's own outer loop.
2. Wall time per accuracy: `adaptive_bench timing` (physim's dopri5 and odeint's
   controlled runge_kutta_dopri5 on the same C++ right-hand side); this script
   adds the comparison at equal achieved error (log-log interpolation of odeint's
   curve at physim's error).

usage: hairer_compare.py [--bench PATH] [--repeats N] [--json OUT] [--skip-timing]
Prints Markdown tables on stdout; --json writes every figure.
"""
import argparse
import json
import math
import pathlib
import platform
import subprocess
import sys

import numpy as np

try:
    import scipy
    from scipy.integrate import ode
except ImportError:  # the run_adaptive script installs it; say so plainly otherwise
    sys.exit("hairer_compare.py needs scipy in this interpreter: "
             f"{sys.executable} -m pip install scipy (tools/bench/run_adaptive does this)")

REPO = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_BENCH = REPO / "build-bench" / "tools" / "bench" / "adaptive_bench"
# 5% agreement target for the evaluation counts.
COUNT_TARGET = 0.05


def bench_lines(bench, *args):
    """Runs adaptive_bench with args; returns its JSON lines."""
    proc = subprocess.run([str(bench), *args], check=True, capture_output=True, text=True)
    return [json.loads(line) for line in proc.stdout.splitlines() if line.strip()]


# ---------------------------------------------------------------------------
# Right-hand sides, operation for operation those of adaptive_bench.cpp.

def kepler_rhs(_t, y):
    """q'' = -q / |q|^3 with GM = 1; r3 = r2 sqrt(r2) as in kepler_rhs()."""
    r2 = y[0] * y[0] + y[1] * y[1]
    r3 = r2 * math.sqrt(r2)
    return [y[2], y[3], -y[0] / r3, -y[1] / r3]


def make_nbody_rhs(bodies, mass, softening):
    """Softened gravitation, G = 1. The C++ loop adds, for each i, the pulls of
    j = 0..n-1 in order (skipping j = i); here the loop over j runs outside and all
    i at once, which adds the same terms in the same order. The j = i term is
    w * 0 = 0 exactly, so it is added instead of skipped."""
    eps2 = softening * softening

    def rhs(_t, y):
        x = y[: 3 * bodies].reshape(bodies, 3)
        ax = np.zeros(bodies)
        ay = np.zeros(bodies)
        az = np.zeros(bodies)
        for j in range(bodies):
            dx = x[j, 0] - x[:, 0]
            dy = x[j, 1] - x[:, 1]
            dz = x[j, 2] - x[:, 2]
            r2 = dx * dx + dy * dy + dz * dz + eps2
            w = mass / (r2 * np.sqrt(r2))
            ax = ax + w * dx
            ay = ay + w * dy
            az = az + w * dz
        out = np.empty_like(y)
        out[: 3 * bodies] = y[3 * bodies:]
        out[3 * bodies:] = np.column_stack((ax, ay, az)).ravel()
        return out

    return rhs


def rhs_for(problem):
    if problem["problem"].startswith("kepler"):
        return kepler_rhs
    p = problem["parameters"]
    return make_nbody_rhs(p["bodies"], p["mass"], p["softening"])


def run_scipy(problem, method, tol):
    """One call of Hairer's code (SciPy's wrapper) from t0 to t_end."""
    solver = ode(rhs_for(problem)).set_integrator(method, rtol=tol, atol=tol, first_step=0.0,
                                                  nsteps=10_000_000)
    solver.set_initial_value(np.array(problem["y0"], dtype=float), problem["t0"])
    y = solver.integrate(problem["t_end"])
    nfcn, nstep, naccpt, nrejct = (int(v) for v in solver._integrator.iwork[16:20])
    error = float(np.max(np.abs(y - np.array(problem["reference"]))))
    return {"ok": bool(solver.successful()), "nfcn": nfcn, "nstep": nstep, "naccpt": naccpt,
            "nrejct": nrejct, "error": error, "y_end": [float(v) for v in y]}


# ---------------------------------------------------------------------------
# Tables.

def fmt(x, digits=2):
    return "–" if x is None else f"{x:.{digits}e}"


# physim controller variants (adaptive_bench counts), in the order they are tried
# as explanations of a difference, with what each changes.
VARIANTS = {
    "physim_default": "its defaults",
    "scipy_dfactor": "dfactor 0.3",
    "scipy_dfactor_c_reject": "dfactor 0.3 + C rejection rule",
}
STATS = ("nfcn", "nstep", "naccpt", "nrejct")


def counts_section(bench, problems):
    physim = {(r["problem"], r["method"], r["variant"], r["tol"]): r for r in bench_lines(bench, "counts")}
    rows = []
    for problem in problems:
        for method in ("dopri5", "dop853"):
            tols = sorted({k[3] for k in physim if k[0] == problem["problem"] and k[1] == method}, reverse=True)
            for tol in tols:
                theirs = run_scipy(problem, method, tol)
                row = {"problem": problem["problem"], "method": method, "tol": tol,
                       "scipy": {k: theirs[k] for k in ("ok", *STATS, "error")}, "variants": {}}
                for variant in VARIANTS:
                    mine = physim.get((problem["problem"], method, variant, tol))
                    if mine is None:
                        continue
                    row["variants"][variant] = {
                        **{k: mine[k] for k in ("ok", *STATS, "error")},
                        "identical_counts": all(mine[k] == theirs[k] for k in STATS),
                        "end_state_distance": float(np.max(np.abs(np.array(mine["y_end"]) -
                                                                  np.array(theirs["y_end"])))),
                    }
                row["physim"] = row["variants"]["physim_default"]
                row["nfcn_ratio"] = row["physim"]["nfcn"] / theirs["nfcn"]
                row["within_target"] = abs(row["nfcn_ratio"] - 1.0) <= COUNT_TARGET
                # The setting that explains SciPy's run best: identical counts, then the
                # closest end state (0 when the arithmetic is the same bit for bit).
                matches = [(r["end_state_distance"], i, v) for i, (v, r) in enumerate(row["variants"].items())
                           if r["identical_counts"]]
                row["reproduced_by"] = min(matches)[2] if matches else None
                rows.append(row)

    print("## Work per accuracy: physim vs Hairer's codes (scipy.integrate.ode)\n")
    print("nfcn / nstep / naccpt / nrejct are Hairer's IWORK(17..20); ratio = physim nfcn / SciPy nfcn; "
          "errors are max-norm end-point errors against the reference; the last columns name the physim "
          "controller setting that reproduces SciPy's four counts exactly and how far its end state is "
          "from SciPy's.\n")
    for problem in problems:
        print(f"### {problem['description']}\n")
        print(f"reference: {problem['reference_kind']}, uncertainty {problem['reference_uncertainty']:.1e}\n")
        for method in ("dopri5", "dop853"):
            print(f"**{method}**\n")
            print("| tol | physim nfcn / nstep / naccpt / nrejct | SciPy nfcn / nstep / naccpt / nrejct "
                  "| ratio | physim error | SciPy error | SciPy's counts = physim with | end-state distance |")
            print("|---|---|---|---|---|---|---|---|")
            for row in rows:
                if row["problem"] != problem["problem"] or row["method"] != method:
                    continue
                a, b = row["physim"], row["scipy"]
                how = row["reproduced_by"]
                distance = fmt(row["variants"][how]["end_state_distance"], 1) if how else "–"
                print(f"| {row['tol']:.0e} | {' / '.join(str(a[k]) for k in STATS)} "
                      f"| {' / '.join(str(b[k]) for k in STATS)} "
                      f"| {row['nfcn_ratio']:.3f} | {fmt(a['error'])} | {fmt(b['error'])} "
                      f"| {VARIANTS[how] if how else 'none'} | {distance} |")
            print()
    return rows


def interpolate_seconds(points, error):
    """Cost (seconds, or evaluations) at `error` on a curve of (tol, error, cost)
    points, by linear interpolation of log cost against log error between the
    first pair of consecutive tolerances whose errors bracket it; None outside
    the curve."""
    points = sorted(points, key=lambda p: -p[0])  # loosest tolerance first
    for (_, e0, s0), (_, e1, s1) in zip(points, points[1:]):
        lo, hi = min(e0, e1), max(e0, e1)
        if lo <= error <= hi and e0 > 0 and e1 > 0 and e0 != e1:
            w = (math.log(error) - math.log(e0)) / (math.log(e1) - math.log(e0))
            return math.exp(math.log(s0) + w * (math.log(s1) - math.log(s0)))
    return None


def timing_section(bench, problems, repeats):
    lines = bench_lines(bench, "timing", "--repeats", str(repeats))
    skipped = [l for l in lines if l.get("odeint") == "skipped"]
    print("## Wall time per accuracy: physim dopri5 vs Boost.Odeint runge_kutta_dopri5\n")
    if skipped:
        print(f"Odeint comparison skipped: {skipped[0]['reason']}\n")
    else:
        print("Medians of the per-run wall time; the two are timed in alternation and 'ratio, equal tol' "
              "is the median of the per-round ratios physim / Odeint. Odeint's max-norm control makes it "
              "more accurate at a given tolerance, so its time and evaluations are also interpolated "
              "(log-log, between neighbouring tolerances) at physim's achieved end-point error; "
              "'ratio, equal error' is the equal-tolerance ratio times Odeint's evaluations at this "
              "tolerance over those at physim's error (Odeint's time per evaluation is nearly constant, "
              "and this keeps load noise between tolerances out of the figure).\n")
    by_key = {(l["problem"], l["implementation"], l["tol"]): l for l in lines if "implementation" in l}
    rows = []
    summaries = {}
    for problem in problems:
        name = problem["problem"]
        tols = sorted({k[2] for k in by_key if k[0] == name}, reverse=True)
        odeint_runs = [by_key[(name, "odeint_dopri5", t)] for t in tols if (name, "odeint_dopri5", t) in by_key]
        odeint_curve = [(r["tol"], r["error"], r["seconds"]) for r in odeint_runs]
        odeint_evaluations = [(r["tol"], r["error"], r["evaluations"]) for r in odeint_runs]
        print(f"### {problem['description']}\n")
        print("| tol | physim [µs] | evals | error | Odeint [µs] | evals | error "
              "| ratio, equal tol | Odeint at physim's error [µs] / evals | ratio, equal error |")
        print("|---|---|---|---|---|---|---|---|---|---|")
        for tol in tols:
            mine = by_key[(name, "physim_dopri5", tol)]
            theirs = by_key.get((name, "odeint_dopri5", tol))
            row = {"problem": name, "tol": tol, "physim": mine, "odeint": theirs}
            head = f"| {tol:.0e} | {1e6 * mine['seconds']:.1f} | {mine['evaluations']} | {fmt(mine['error'])} "
            if theirs:
                row["ratio_equal_tol"] = mine["paired_ratio_to_odeint"]
                at_error = interpolate_seconds(odeint_curve, mine["error"])
                row["odeint_seconds_at_physim_error"] = at_error
                row["ratio_equal_error_interpolated_time"] = None if at_error is None else mine["seconds"] / at_error
                evaluations = interpolate_seconds(odeint_evaluations, mine["error"])
                row["odeint_evaluations_at_physim_error"] = evaluations
                # Headline figure: the paired ratio at this tolerance, scaled by how many
                # evaluations Odeint needs at physim's error instead of at this tolerance
                # (its time per evaluation hardly changes with the tolerance), which keeps
                # load noise between separately timed tolerances out of it.
                row["ratio_equal_error"] = (None if evaluations is None else
                                            row["ratio_equal_tol"] * theirs["evaluations"] / evaluations)
                at_text = "–" if at_error is None else f"{1e6 * at_error:.1f} / {evaluations:.0f}"
                ratio_text = "–" if at_error is None else f"{row['ratio_equal_error']:.2f}"
                print(head + f"| {1e6 * theirs['seconds']:.1f} | {theirs['evaluations']} | {fmt(theirs['error'])} "
                      f"| {row['ratio_equal_tol']:.2f} | {at_text} | {ratio_text} |")
            else:
                print(head + "| – | – | – | – | – | – |")
            rows.append(row)
        print()
        summary = timing_summary([r for r in rows if r["problem"] == name])
        if summary:
            summaries[name] = summary
            print(f"Geometric means over the tolerances: physim / Odeint = {summary['ratio_equal_tol']:.2f} at equal "
                  f"tolerance ({summary['ratio_equal_tol_min']:.2f}–{summary['ratio_equal_tol_max']:.2f}), "
                  f"{summary['ratio_equal_error']:.2f} at equal error ({summary['ratio_equal_error_min']:.2f}–"
                  f"{summary['ratio_equal_error_max']:.2f}); evaluations at equal error "
                  f"{summary['evaluation_ratio_equal_error']:.2f}; time per evaluation "
                  f"{1e6 * summary['physim_seconds_per_evaluation']:.3f} µs vs "
                  f"{1e6 * summary['odeint_seconds_per_evaluation']:.3f} µs (tightest tolerance).\n")
    return {"skipped": bool(skipped), "rows": rows, "summary": summaries}


def geometric_mean(values):
    return math.exp(sum(math.log(v) for v in values) / len(values))


def timing_summary(rows):
    """Geometric means and ranges of the physim / Odeint ratios of one problem."""
    paired = [r for r in rows if r.get("odeint")]
    equal_error = [r for r in paired if r.get("ratio_equal_error")]
    if not paired or not equal_error:
        return None
    tight = min(paired, key=lambda r: r["tol"])
    tol_ratios = [r["ratio_equal_tol"] for r in paired]
    error_ratios = [r["ratio_equal_error"] for r in equal_error]
    return {
        "ratio_equal_tol": geometric_mean(tol_ratios),
        "ratio_equal_tol_min": min(tol_ratios), "ratio_equal_tol_max": max(tol_ratios),
        "ratio_equal_error": geometric_mean(error_ratios),
        "ratio_equal_error_min": min(error_ratios), "ratio_equal_error_max": max(error_ratios),
        "evaluation_ratio_equal_error": geometric_mean(
            [r["physim"]["evaluations"] / r["odeint_evaluations_at_physim_error"] for r in equal_error]),
        "physim_seconds_per_evaluation": tight["physim"]["seconds"] / tight["physim"]["evaluations"],
        "odeint_seconds_per_evaluation": tight["odeint"]["seconds"] / tight["odeint"]["evaluations"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bench", default=str(DEFAULT_BENCH), help="adaptive_bench binary")
    parser.add_argument("--repeats", type=int, default=7, help="timed samples per point (median)")
    parser.add_argument("--json", help="write every figure to this file")
    parser.add_argument("--skip-timing", action="store_true")
    args = parser.parse_args()

    problems = bench_lines(args.bench, "problems")
    result = {"scipy_version": scipy.__version__, "numpy_version": np.__version__,
              "python": platform.python_version(), "problems": problems}
    print(f"SciPy {scipy.__version__} (its DOP codes: {dop_backend()})\n")
    result["scipy_dop_backend"] = dop_backend()
    result["counts"] = counts_section(args.bench, problems)
    if not args.skip_timing:
        result["timing"] = timing_section(args.bench, problems, args.repeats)
    if args.json:
        pathlib.Path(args.json).parent.mkdir(parents=True, exist_ok=True)
        pathlib.Path(args.json).write_text(json.dumps(result, indent=1))


def dop_backend():
    """Whether SciPy's _dop extension is Hairer's Fortran (f2py, linked to
    libgfortran: SciPy up to 1.16) or the C translation SciPy ships since 1.17."""
    import scipy.integrate._dop as dop
    try:
        linked = subprocess.run(["ldd", dop.__file__], capture_output=True, text=True).stdout
    except OSError:
        return "unknown"
    return "Fortran (f2py)" if "gfortran" in linked else "C translation of the Fortran"


if __name__ == "__main__":
    main()

"""Plots of rocketgym's output files (PNG, matplotlib's Agg renderer; no display needed).

    python3 -m rocketgym.plot INPUT [INPUT ...] [--out DIR] [--overlay] [--window N] [--dpi N]

Each INPUT's kind is detected:
  simulate CSV      (t,x,y,z,...,ax,...,engines; .csv or .csv.gz)  -> X, Y, Z against time, the
                    X acceleration against time, Y against X and Z against X (paper Figs 14-30);
                    with --overlay several simulate CSVs share one set of figures;
  linearize CSV     (t,x_nonlinear,x_linear,...; from linearize --compare) -> X, Y, Z of both
                    models against time and the linear model's deviation (paper Figs 31-34);
  train run dir     (progress.csv, optional summary.json) -> the learning curve: return, bound
                    fraction (return / bound over a moving window) with the baselines of
                    summary.json, and the success rate;
  sensitivity dir   (histograms.csv and/or samples.csv, summary.json) -> a histogram per
                    parameter and of the objective, and the Sobol indices S1 and ST as bars.
A file inside a run or sensitivity directory (progress.csv, histograms.csv, summary.json) stands
for its directory. Files are written to --out (default: the current directory), named
<input name>_<figure>.png; their paths are printed. Needs no rocketgym library.
"""

import argparse
import csv
import gzip
import io
import json
import math
import os
import sys
import zlib

import numpy as np

__all__ = ["detect", "plot_simulate", "plot_compare", "plot_train", "plot_sensitivity", "plot_paths", "main"]

SIMULATE_COLUMNS = ("t", "x", "y", "z", "ax")
COMPARE_COLUMNS = ("t", "x_nonlinear", "x_linear", "y_nonlinear", "y_linear", "z_nonlinear", "z_linear")


class PlotError(ValueError):
    """An input that cannot be plotted."""


# What a damaged input file raises while it is read: bytes that are not UTF-8, a truncated or
# corrupt gzip stream, a line the csv module refuses.
_READ_ERRORS = (UnicodeDecodeError, EOFError, gzip.BadGzipFile, zlib.error, csv.Error)


# -- reading ---------------------------------------------------------------------------------------


def _open_text(path):
    with open(path, "rb") as f:
        magic = f.read(2)
    if magic == b"\x1f\x8b":
        return io.TextIOWrapper(gzip.open(path, "rb"), encoding="utf-8", newline="")
    return open(path, encoding="utf-8", newline="")


def _header(path):
    with _open_text(path) as f:
        line = f.readline()
    return [c.strip() for c in line.strip().split(",")]


def read_csv(path):
    """Reads a CSV with a header into {column: array}; numeric columns become float64 arrays,
    others stay lists of strings."""
    try:
        with _open_text(path) as f:
            rows = list(csv.reader(f))
    except _READ_ERRORS as e:
        raise PlotError(f"{path}: cannot read: {e}") from None
    if not rows:
        raise PlotError(f"{path}: empty file")
    names = [c.strip() for c in rows[0]]
    body = [r for r in rows[1:] if r and not r[0].startswith("#")]
    cols = {}
    for j, name in enumerate(names):
        vals = [r[j].strip() if j < len(r) else "" for r in body]
        try:
            cols[name] = np.array([float(v) if v else math.nan for v in vals], dtype=np.float64)
        except ValueError:
            cols[name] = vals
    return cols


def _need(cols, names, path):
    missing = [n for n in names if n not in cols or not isinstance(cols[n], np.ndarray)]
    if missing:
        raise PlotError(f"{path}: missing numeric column(s) {', '.join(missing)}")


def detect(path):
    """Returns (kind, path) with kind "simulate", "compare", "train" or "sensitivity"; a file of
    a run or sensitivity directory is replaced by its directory."""
    if os.path.isdir(path):
        if os.path.isfile(os.path.join(path, "progress.csv")):
            return "train", path
        if os.path.isfile(os.path.join(path, "histograms.csv")) or os.path.isfile(os.path.join(path, "samples.csv")):
            return "sensitivity", path
        raise PlotError(f"{path}: a directory with neither progress.csv (train) nor histograms.csv (sensitivity)")
    if not os.path.isfile(path):
        raise PlotError(f"{path}: no such file or directory")
    base = os.path.basename(path)
    parent = os.path.dirname(os.path.abspath(path))
    if base == "progress.csv":
        return "train", parent
    if base in ("histograms.csv", "samples.csv"):
        return "sensitivity", parent
    if base == "summary.json":
        return detect(parent)
    try:
        cols = set(_header(path))
    except (OSError,) + _READ_ERRORS as e:
        raise PlotError(f"{path}: cannot read: {e}") from None
    if set(COMPARE_COLUMNS) <= cols:
        return "compare", path
    if set(SIMULATE_COLUMNS) <= cols:
        return "simulate", path
    raise PlotError(f"{path}: not a simulate CSV (t,x,y,z,...,ax,...) nor a linearize --compare CSV "
                    "(t,x_nonlinear,x_linear,...)")


def _stem(path):
    base = os.path.basename(os.path.normpath(os.path.abspath(path)))
    for ext in (".gz", ".csv", ".json"):
        if base.endswith(ext):
            base = base[: -len(ext)]
    return base or "plot"


# -- figures ---------------------------------------------------------------------------------------


def _figure(figsize=(6.4, 4.4)):
    from matplotlib.figure import Figure  # the object API: no pyplot, no global backend

    return Figure(figsize=figsize, layout="constrained")


def _save(fig, out_dir, name, dpi, written):
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name + ".png")
    fig.savefig(path, dpi=dpi)
    written.append(path)
    return path


def _line_figure(series, xlabel, ylabel, title):
    fig = _figure()
    ax = fig.add_subplot()
    for x, y, label, style in series:
        ax.plot(x, y, style or "-", label=label)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(True, alpha=0.3)
    if any(s[2] for s in series):
        ax.legend()
    return fig


SIMULATE_FIGURES = (
    # (name, x column, y column, x label, y label, title)
    ("x_t", "t", "x", "t (s)", "X (m)", "Altitude X"),
    ("y_t", "t", "y", "t (s)", "Y (m)", "Lateral displacement Y"),
    ("z_t", "t", "z", "t (s)", "Z (m)", "Lateral displacement Z"),
    ("ax_t", "t", "ax", "t (s)", "dVx/dt (m/s²)", "X acceleration"),
    ("y_x", "x", "y", "X (m)", "Y (m)", "Y against X"),
    ("z_x", "x", "z", "X (m)", "Z (m)", "Z against X"),
)


def _engines_label(cols):
    e = cols.get("engines")
    if isinstance(e, list) and e:
        names = list(dict.fromkeys(e))
        return names[0] if len(names) == 1 else " then ".join(names[:3]) + (" ..." if len(names) > 3 else "")
    return None


def plot_simulate(paths, out_dir, dpi=100, prefix=None):
    """Figures of one or several (overlaid) simulate CSVs. Returns the paths written."""
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    data = []
    for p in paths:
        cols = read_csv(p)
        _need(cols, SIMULATE_COLUMNS, p)
        data.append((p, cols))
    prefix = prefix or (_stem(paths[0]) if len(paths) == 1 else "simulate")
    written = []
    for name, xc, yc, xl, yl, title in SIMULATE_FIGURES:
        series = []
        for p, cols in data:
            label = _stem(p) if len(data) > 1 else None
            series.append((cols[xc], cols[yc], label, None))
        if len(data) == 1:
            eng = _engines_label(data[0][1])
            title = f"{title} ({eng})" if eng else title
        fig = _line_figure(series, xl, yl, title)
        _save(fig, out_dir, f"{prefix}_{name}", dpi, written)
    return written


def plot_compare(path, out_dir, dpi=100, prefix=None):
    """Figures of a linearize --compare CSV: each axis for both models, and the deviation."""
    cols = read_csv(path)
    _need(cols, COMPARE_COLUMNS, path)
    prefix = prefix or _stem(path)
    t = cols["t"]
    written = []
    for axis in ("x", "y", "z"):
        fig = _line_figure(
            [(t, cols[f"{axis}_nonlinear"], "nonlinear", "-"), (t, cols[f"{axis}_linear"], "linear", "--")],
            "t (s)", f"{axis.upper()} (m)", f"{axis.upper()}: nonlinear and linearized models")
        _save(fig, out_dir, f"{prefix}_{axis}", dpi, written)
    fig = _line_figure([(t, cols[f"{a}_linear"] - cols[f"{a}_nonlinear"], f"{a.upper()}", None) for a in "xyz"],
                       "t (s)", "linear − nonlinear (m)", "Deviation of the linearized model")
    _save(fig, out_dir, f"{prefix}_deviation", dpi, written)
    return written


def _moving_sum(v, w):
    c = np.concatenate(([0.0], np.cumsum(np.nan_to_num(v))))
    lo = np.maximum(np.arange(len(v)) + 1 - w, 0)
    return c[np.arange(len(v)) + 1] - c[lo]


def _moving_count(n, w):
    i = np.arange(n) + 1
    return np.minimum(i, w).astype(np.float64)


def _summary(path):
    """summary.json of a run or sensitivity directory as a dict ({} when there is none)."""
    if not os.path.isfile(path):
        return {}
    try:
        with open(path, encoding="utf-8") as f:
            summary = json.load(f)
    except (OSError, ValueError) as e:
        raise PlotError(f"{path}: {e}") from None
    if not isinstance(summary, dict):
        raise PlotError(f"{path}: not a JSON object")
    return summary


def _number(v, where):
    if isinstance(v, (int, float)) and not isinstance(v, bool):
        return float(v)
    raise PlotError(f"{where}: not a number: {v!r}")


def _baselines(summary):
    """[(name, bound_fraction or None, mean_return or None)] from summary.json's baselines,
    which may map names to numbers (bound fractions) or to objects, or be a list of objects."""
    b = summary.get("baselines") if isinstance(summary, dict) else None
    items = []
    if isinstance(b, dict):
        items = list(b.items())
    elif isinstance(b, list):
        for k, e in enumerate(b):
            if isinstance(e, dict):
                items.append((str(e.get("name", e.get("policy", e.get("kind", f"baseline {k}")))), e))
    out = []
    for name, v in items:
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            out.append((name, float(v), None))
        elif isinstance(v, dict):
            bf, mr = v.get("bound_fraction"), v.get("mean_return")
            bf = float(bf) if isinstance(bf, (int, float)) and not isinstance(bf, bool) else None
            mr = float(mr) if isinstance(mr, (int, float)) and not isinstance(mr, bool) else None
            if bf is not None or mr is not None:
                out.append((name, bf, mr))
    return out


def _final_eval(summary):
    """The trained policy's held-out evaluation in summary.json, if any: (bound_fraction, mean_return)."""
    if not isinstance(summary, dict):
        return None
    for key in ("evaluation", "eval", "final", "policy"):
        e = summary.get(key)
        if isinstance(e, dict) and isinstance(e.get("bound_fraction"), (int, float)):
            mr = e.get("mean_return")
            return float(e["bound_fraction"]), (float(mr) if isinstance(mr, (int, float)) else None)
    return None


def plot_train(run_dir, out_dir, dpi=100, window=None, prefix=None):
    """The learning curve of a train run directory."""
    progress = os.path.join(run_dir, "progress.csv")
    cols = read_csv(progress)
    _need(cols, ("return",), progress)
    ret = cols["return"]
    n = len(ret)
    if n == 0:
        raise PlotError(f"{progress}: no rows")
    x = cols["episode"] if isinstance(cols.get("episode"), np.ndarray) else np.arange(1, n + 1, dtype=np.float64)
    w = int(window) if window else max(1, n // 50)
    summary = _summary(os.path.join(run_dir, "summary.json"))
    baselines = _baselines(summary)
    final = _final_eval(summary)
    bound = cols.get("bound") if isinstance(cols.get("bound"), np.ndarray) else None
    success = cols.get("success") if isinstance(cols.get("success"), np.ndarray) else None
    panels = 1 + (bound is not None) + (success is not None)
    fig = _figure((7.0, 2.6 * panels + 0.6))
    axes = fig.subplots(panels, 1, sharex=True, squeeze=False)[:, 0]
    cnt = _moving_count(n, w)

    ax = axes[0]
    ax.plot(x, ret, ".", ms=2, alpha=0.25, color="C0", label="episode")
    ax.plot(x, _moving_sum(ret, w) / cnt, "-", color="C0", label=f"mean of {w}")
    for k, (name, _, mr) in enumerate(baselines):
        if mr is not None:
            ax.axhline(mr, ls="--", lw=1, color=f"C{k + 2}", label=name)
    if final and final[1] is not None:
        ax.axhline(final[1], ls=":", lw=1.5, color="k", label="trained (evaluation)")
    ax.set_ylabel("return (m)")
    ax.set_title(f"Learning curve: {_stem(run_dir)}")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small", loc="best")
    eps = cols.get("epsilon")  # the tabular agent's column (the linear agent's is "iteration")
    if isinstance(eps, np.ndarray) and np.nanmax(eps) <= 1.0 and np.nanmin(eps) >= 0.0:
        tw = ax.twinx()
        tw.plot(x, eps, "-", lw=1, color="C1", alpha=0.7)
        tw.set_ylabel("epsilon", color="C1")
    i = 1
    if bound is not None:
        ax = axes[i]
        i += 1
        sb = _moving_sum(bound, w)
        with np.errstate(invalid="ignore", divide="ignore"):
            frac = np.where(sb > 0, _moving_sum(ret, w) / sb, np.nan)
        ax.plot(x, frac, "-", color="C0", label=f"return / bound over {w}")
        for k, (name, bf, _) in enumerate(baselines):
            if bf is not None:
                ax.axhline(bf, ls="--", lw=1, color=f"C{k + 2}", label=name)
        if final:
            ax.axhline(final[0], ls=":", lw=1.5, color="k", label="trained (evaluation)")
        ax.axhline(1.0, ls="-", lw=0.5, color="gray")
        ax.set_ylabel("bound fraction")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small", loc="best")
    if success is not None:
        ax = axes[i]
        ax.plot(x, _moving_sum(success, w) / cnt, "-", color="C3")
        ax.set_ylim(-0.02, 1.02)
        ax.set_ylabel("success rate")
        ax.grid(True, alpha=0.3)
    axes[-1].set_xlabel("episode")
    written = []
    _save(fig, out_dir, f"{prefix or _stem(run_dir)}_learning_curve", dpi, written)
    return written


def _histograms(sens_dir, path_h, path_s):
    """{variable: (lo[], hi[], count[])} from histograms.csv (variable,bin,lo,hi,count), else
    computed from samples.csv's A and B rows."""
    out = {}
    if os.path.isfile(path_h):
        cols = read_csv(path_h)
        _need(cols, ("lo", "hi", "count"), path_h)
        var = cols.get("variable")
        if not isinstance(var, list):
            raise PlotError(f"{path_h}: missing the variable column")
        for name in dict.fromkeys(var):
            sel = np.array([v == name for v in var])
            out[name] = (cols["lo"][sel], cols["hi"][sel], cols["count"][sel])
        return out
    cols = read_csv(path_s)
    mat = cols.get("matrix")
    keep = np.array([m in ("A", "B") for m in mat]) if isinstance(mat, list) else slice(None)
    for name, v in cols.items():
        if name in ("sample", "matrix") or not isinstance(v, np.ndarray):
            continue
        v = v[keep]
        v = v[np.isfinite(v)]
        counts, edges = np.histogram(v, bins=20)
        out[name] = (edges[:-1], edges[1:], counts.astype(np.float64))
    return out


def plot_sensitivity(sens_dir, out_dir, dpi=100, prefix=None):
    """A histogram per parameter and of the objective, and the Sobol indices."""
    prefix = prefix or _stem(sens_dir)
    path_h = os.path.join(sens_dir, "histograms.csv")
    path_s = os.path.join(sens_dir, "samples.csv")
    sp = os.path.join(sens_dir, "summary.json")
    summary = _summary(sp)
    params = summary.get("parameters", {})
    if not isinstance(params, dict):
        raise PlotError(f"{sp}: parameters: not a JSON object")
    written = []
    if os.path.isfile(path_h) or os.path.isfile(path_s):
        for name, (lo, hi, count) in _histograms(sens_dir, path_h, path_s).items():
            fig = _figure()
            ax = fig.add_subplot()
            width = np.where(hi > lo, hi - lo, 1.0)
            ax.bar(lo, count, width=width, align="edge", edgecolor="k", linewidth=0.4,
                   color="C1" if name not in params else "C0")
            objective = name not in params
            ax.set_xlabel(name + (" (objective)" if objective and params else ""))
            ax.set_ylabel("count")
            ax.set_title(f"Histogram of {name}")
            ax.grid(True, axis="y", alpha=0.3)
            safe = "".join(c if c.isalnum() or c in "-_" else "_" for c in name)
            _save(fig, out_dir, f"{prefix}_hist_{safe}", dpi, written)
    names = [n for n, p in params.items() if isinstance(p, dict) and "S1" in p and "ST" in p]
    if names:
        fig = _figure()
        ax = fig.add_subplot()
        xs = np.arange(len(names))
        for off, key, color in ((-0.2, "S1", "C0"), (0.2, "ST", "C3")):
            vals = np.array([_number(params[n][key], f"{sp}: parameters.{n}.{key}") for n in names])
            err = None
            cis = [params[n].get(f"{key}_ci") for n in names]
            if all(isinstance(c, list) and len(c) == 2 for c in cis):
                ci = np.array([[_number(v, f"{sp}: parameters.{n}.{key}_ci") for v in c]
                               for n, c in zip(names, cis)])
                err = np.vstack([np.maximum(vals - ci[:, 0], 0), np.maximum(ci[:, 1] - vals, 0)])
            ax.bar(xs + off, vals, width=0.4, yerr=err, capsize=3, color=color,
                   label={"S1": "first order S1", "ST": "total ST"}[key])
        ax.set_xticks(xs, names)
        ax.axhline(0, color="k", lw=0.5)
        ax.set_ylabel("Sobol index")
        obj = summary.get("objective", "")
        ax.set_title("Sobol indices" + (f" of {obj.split(':')[0]}" if isinstance(obj, str) and obj else ""))
        ax.grid(True, axis="y", alpha=0.3)
        ax.legend()
        _save(fig, out_dir, f"{prefix}_sobol", dpi, written)
    if not written:
        raise PlotError(f"{sens_dir}: nothing to plot (no histograms, samples or Sobol indices)")
    return written


def plot_paths(inputs, out_dir=".", overlay=False, dpi=100, window=None):
    """Detects and plots every input; returns the files written."""
    kinds = [detect(p) for p in inputs]
    written = []
    if overlay:
        sims = [p for k, p in kinds if k == "simulate"]
        if len(sims) > 1:
            written += plot_simulate(sims, out_dir, dpi)
            kinds = [(k, p) for k, p in kinds if k != "simulate"]
    for kind, p in kinds:
        if kind == "simulate":
            written += plot_simulate(p, out_dir, dpi)
        elif kind == "compare":
            written += plot_compare(p, out_dir, dpi)
        elif kind == "train":
            written += plot_train(p, out_dir, dpi, window)
        else:
            written += plot_sensitivity(p, out_dir, dpi)
    return written


def main(argv=None):
    ap = argparse.ArgumentParser(prog="python3 -m rocketgym.plot", description=__doc__.split("\n\n")[0],
                                 epilog=__doc__.split("\n\n", 2)[2], formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("inputs", nargs="+", metavar="INPUT", help="simulate or linearize CSV, train or sensitivity directory")
    ap.add_argument("--out", default=".", metavar="DIR", help="directory for the PNG files (default: .)")
    ap.add_argument("--overlay", action="store_true", help="draw several simulate CSVs on one set of figures")
    ap.add_argument("--window", type=int, default=None, metavar="N",
                    help="moving-average window of learning curves (default: episodes / 50)")
    ap.add_argument("--dpi", type=int, default=100)
    args = ap.parse_args(argv)
    try:
        import matplotlib.figure  # noqa: F401  (an optional dependency: the [plot] extra)
    except ImportError as e:
        print(f"rocketgym.plot: matplotlib is needed ({e}): python3 -m pip install 'rocketgym[plot]'", file=sys.stderr)
        return 1
    try:
        written = plot_paths(args.inputs, args.out, args.overlay, args.dpi, args.window)
    except (PlotError, OSError) as e:
        print(f"rocketgym.plot: {e}", file=sys.stderr)
        return 2
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main())

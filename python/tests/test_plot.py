"""python3 -m rocketgym.plot: detection, and figures whose drawn data are the input's values
(read back from the matplotlib Figure objects), PNGs that change with the data, and one clear
line with exit status 2 on a damaged input."""

import csv
import gzip
import json
import os
import subprocess
import sys

import numpy as np
import pytest

pytest.importorskip("matplotlib", reason="matplotlib is the optional [plot] extra")  # noqa: E402

from rocketgym import plot  # noqa: E402

PNG = b"\x89PNG\r\n\x1a\n"
SIM_HEADER = "t,x,y,z,vx,vy,vz,psi,theta,phi,dpsi,dtheta,dphi,ax,ay,az,ddpsi,ddtheta,ddphi,engines"


def write_simulate(path, n=60, engines="M1D+T1+T2"):
    t = np.arange(n) * 0.1
    with open(path, "w") as f:
        f.write(SIM_HEADER + "\n")
        for k in range(n):
            x = 0.5 * 8 * t[k] ** 2
            state = [x, 0.01 * x, -0.02 * x] + [0.1 * k] * 9  # x, y, z, then vx .. dphi
            deriv = [8.0, 0.1, -0.1, 0.0, 0.0, 0.0]  # ax, ay, az, ddpsi, ddtheta, ddphi
            f.write(",".join(f"{v:.6g}" for v in [t[k]] + state + deriv)
                    + f",{engines if k < n // 2 else 'M1D'}\n")
    return path


def write_compare(path, n=50):
    t = np.arange(n) * 0.1
    with open(path, "w") as f:
        f.write("t,x_nonlinear,x_linear,y_nonlinear,y_linear,z_nonlinear,z_linear\n")
        for k in range(n):
            f.write(",".join(f"{v:.6g}" for v in (t[k], t[k] ** 2, 0.9 * t[k] ** 2, t[k], t[k], -t[k], -1.1 * t[k]))
                    + "\n")
    return path


def write_train(d, n=300, extra=True):
    os.makedirs(d, exist_ok=True)
    rng = np.random.default_rng(0)
    with open(os.path.join(d, "progress.csv"), "w") as f:
        # Columns by name, in another order, with an extra one.
        f.write("episode,bound,return,success,max_altitude,epsilon" + (",wall_time\n" if extra else "\n"))
        for k in range(n):
            bound = rng.uniform(300, 900)
            ok = rng.random() < k / n
            ret = bound * (0.5 + 0.45 * k / n) if ok else 0.0
            f.write(f"{k + 1},{bound:.3f},{ret:.3f},{int(ok)},{ret:.3f},{max(0.05, 1 - k / n):.4f}"
                    + (f",{k * 0.01:.2f}\n" if extra else "\n"))
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump({"trainer": "linear", "baselines": {"idle": {"bound_fraction": 0.08, "mean_return": 50.0},
                                                      "pd": {"bound_fraction": 0.93, "mean_return": 600.0},
                                                      "random": 0.2},
                   "evaluation": {"bound_fraction": 0.95, "mean_return": 620.0}}, f)
    return d


def write_sensitivity(d, params=("m", "h", "F_mld", "F_lat"), bins=10):
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "histograms.csv"), "w") as f:
        f.write("variable,bin,lo,hi,count\n")
        for name in list(params) + ["max_height"]:
            for i in range(bins):
                f.write(f"{name},{i},{i * 10.0:.10g},{(i + 1) * 10.0:.10g},{(i * 7) % 13}\n")
    summary = {"objective": "max_height: the largest altitude X (m)", "max_height": {"mean": 100.0},
               "parameters": {p: {"S1": 0.1 * (k + 1), "S1_ci": [0.05 * (k + 1), 0.15 * (k + 1)],
                                  "ST": 0.12 * (k + 1), "ST_ci": [0.1 * (k + 1), 0.2 * (k + 1)]}
                              for k, p in enumerate(params)}}
    with open(os.path.join(d, "summary.json"), "w") as f:
        json.dump(summary, f)
    return d



@pytest.fixture
def figures(monkeypatch):
    """{figure name: matplotlib Figure} of every figure the plot functions save."""
    saved = {}
    real = plot._save

    def capture(fig, out_dir, name, dpi, written):
        saved[name] = fig
        return real(fig, out_dir, name, dpi, written)

    monkeypatch.setattr(plot, "_save", capture)
    return saved


def assert_pngs(paths, out_dir, count):
    assert len(paths) == count, paths
    for p in paths:
        assert os.path.dirname(os.path.abspath(p)) == os.path.abspath(out_dir)
        with open(p, "rb") as f:
            assert f.read(8) == PNG


def lines_of(fig, panel=0):
    return fig.axes[panel].get_lines()


def test_detect(tmp_path):
    s = write_simulate(str(tmp_path / "s.csv"))
    c = write_compare(str(tmp_path / "c.csv"))
    t = write_train(str(tmp_path / "run"))
    z = write_sensitivity(str(tmp_path / "sens"))
    assert plot.detect(s) == ("simulate", s)
    assert plot.detect(c) == ("compare", c)
    assert plot.detect(t) == ("train", t)
    assert plot.detect(os.path.join(t, "progress.csv"))[0] == "train"
    assert plot.detect(os.path.join(t, "summary.json"))[0] == "train"
    assert plot.detect(z) == ("sensitivity", z)
    other = tmp_path / "o.csv"
    other.write_text("a,b\n1,2\n")
    for bad in (str(other), str(tmp_path / "missing.csv"), str(tmp_path)):
        with pytest.raises(plot.PlotError):
            plot.detect(bad)


def test_simulate_figures_draw_the_csv_columns(tmp_path, figures):
    out = tmp_path / "out"
    s = write_simulate(str(tmp_path / "flight.csv"))
    assert_pngs(plot.plot_simulate(s, str(out)), out, 6)
    assert sorted(os.listdir(out)) == sorted(f"flight_{n}.png" for n in ("x_t", "y_t", "z_t", "ax_t", "y_x", "z_x"))
    cols = plot.read_csv(s)
    raw = np.loadtxt(s, delimiter=",", skiprows=1, usecols=range(19))
    np.testing.assert_array_equal(cols["x"], raw[:, 1])
    for name, xc, yc in (("x_t", "t", "x"), ("y_t", "t", "y"), ("z_t", "t", "z"), ("ax_t", "t", "ax"),
                         ("y_x", "x", "y"), ("z_x", "x", "z")):
        (line,) = lines_of(figures[f"flight_{name}"])
        np.testing.assert_array_equal(line.get_xdata(), cols[xc], err_msg=name)
        np.testing.assert_array_equal(line.get_ydata(), cols[yc], err_msg=name)
    assert figures["flight_x_t"].axes[0].get_title() == "Altitude X (M1D+T1+T2 then M1D)"


def test_overlaid_simulate_figures_draw_one_labelled_line_per_input(tmp_path, figures):
    a = write_simulate(str(tmp_path / "a.csv"))
    b = write_simulate(str(tmp_path / "b.csv"), n=30, engines="M1D+T1")
    assert_pngs(plot.plot_paths([a, b], str(tmp_path / "ov"), overlay=True), tmp_path / "ov", 6)
    la, lb = lines_of(figures["simulate_z_x"])
    assert (la.get_label(), lb.get_label()) == ("a", "b")
    np.testing.assert_array_equal(lb.get_ydata(), plot.read_csv(b)["z"])
    assert len(lb.get_xdata()) == 30


def test_a_gzipped_simulate_csv_draws_the_same_data(tmp_path, figures):
    s = write_simulate(str(tmp_path / "f.csv"))
    with open(s, "rb") as f, gzip.open(str(tmp_path / "g.csv.gz"), "wb") as g:
        g.write(f.read())
    assert_pngs(plot.plot_paths([str(tmp_path / "g.csv.gz")], str(tmp_path / "o")), tmp_path / "o", 6)
    np.testing.assert_array_equal(lines_of(figures["g_x_t"])[0].get_ydata(), plot.read_csv(s)["x"])


def test_the_png_changes_with_the_data_and_only_with_it(tmp_path):
    a = write_simulate(str(tmp_path / "a.csv"))
    first = plot.plot_simulate(a, str(tmp_path / "o1"))
    again = plot.plot_simulate(a, str(tmp_path / "o2"))
    lines = open(a).read().splitlines()
    fields = lines[30].split(",")
    fields[1] = str(float(fields[1]) + 50.0)  # one altitude sample moved by 50 m
    lines[30] = ",".join(fields)
    with open(a, "w") as f:
        f.write("\n".join(lines) + "\n")
    changed = plot.plot_simulate(a, str(tmp_path / "o3"))

    def png(p):
        with open(p, "rb") as f:
            return f.read()

    assert [png(p) for p in first] == [png(p) for p in again]
    # x_t, y_x and z_x use X; y_t, z_t and ax_t do not.
    differs = [png(p) != png(q) for p, q in zip(first, changed)]
    assert differs == [True, False, False, False, True, True]


def test_compare_figures_draw_both_models_and_their_difference(tmp_path, figures):
    c = write_compare(str(tmp_path / "cmp.csv"))
    assert_pngs(plot.plot_compare(c, str(tmp_path / "o")), tmp_path / "o", 4)
    cols = plot.read_csv(c)
    for axis in "xyz":
        nl, li = lines_of(figures[f"cmp_{axis}"])
        assert (nl.get_label(), li.get_label()) == ("nonlinear", "linear")
        np.testing.assert_array_equal(nl.get_ydata(), cols[f"{axis}_nonlinear"])
        np.testing.assert_array_equal(li.get_ydata(), cols[f"{axis}_linear"])
    for line, axis in zip(lines_of(figures["cmp_deviation"]), "xyz"):
        np.testing.assert_array_equal(line.get_ydata(), cols[f"{axis}_linear"] - cols[f"{axis}_nonlinear"])


def _moving_mean(v, w):
    return np.array([v[max(0, i + 1 - w): i + 1].mean() for i in range(len(v))])


@pytest.mark.parametrize("extra", [True, False])
def test_the_learning_curve_draws_the_progress_rows_and_the_summarys_lines(tmp_path, figures, extra):
    t = write_train(str(tmp_path / "run"), extra=extra)
    assert_pngs(plot.plot_train(t, str(tmp_path / "o"), window=10), tmp_path / "o", 1)
    fig = figures["run_learning_curve"]
    with open(os.path.join(t, "progress.csv")) as f:
        table = list(csv.DictReader(f))
    rows = {k: np.array([float(r[k]) for r in table]) for k in table[0]}
    ret, bound, ok = rows["return"], rows["bound"], rows["success"]
    episode_dots, mean_line, *hlines = lines_of(fig, 0)
    np.testing.assert_array_equal(episode_dots.get_xdata(), rows["episode"])
    np.testing.assert_array_equal(episode_dots.get_ydata(), ret)
    np.testing.assert_allclose(mean_line.get_ydata(), _moving_mean(ret, 10), rtol=1e-12)
    # The baselines' and the evaluation's mean returns of summary.json, as horizontal lines.
    assert {h.get_label(): h.get_ydata()[0] for h in hlines} == {"idle": 50.0, "pd": 600.0,
                                                                  "trained (evaluation)": 620.0}
    assert fig.axes[3].get_ylabel() == "epsilon"  # the twin axis of the first panel, added last
    frac, *hlines = lines_of(fig, 1)
    sums = np.array([ret[max(0, i - 9): i + 1].sum() / bound[max(0, i - 9): i + 1].sum() for i in range(len(ret))])
    np.testing.assert_allclose(frac.get_ydata(), sums, rtol=1e-12)
    assert {h.get_label(): h.get_ydata()[0] for h in hlines if h.get_label()[0] != "_"} == {
        "idle": 0.08, "pd": 0.93, "random": 0.2, "trained (evaluation)": 0.95}
    (success,) = lines_of(fig, 2)
    np.testing.assert_allclose(success.get_ydata(), _moving_mean(ok, 10), rtol=1e-12)


def test_a_learning_curve_needs_only_the_return_column(tmp_path, figures):
    d = tmp_path / "r"
    d.mkdir()
    (d / "progress.csv").write_text("return\n1\n2\n3\n")
    assert_pngs(plot.plot_train(str(d), str(tmp_path / "o")), tmp_path / "o", 1)
    fig = figures["r_learning_curve"]
    assert len(fig.axes) == 1
    np.testing.assert_array_equal(lines_of(fig)[0].get_xydata(), [[1, 1], [2, 2], [3, 3]])


def test_sensitivity_figures_draw_the_histogram_counts_and_the_sobol_indices(tmp_path, figures):
    z = write_sensitivity(str(tmp_path / "sens"))
    paths = plot.plot_sensitivity(z, str(tmp_path / "o"))
    assert_pngs(paths, tmp_path / "o", 6)  # 4 parameters, the objective, the Sobol bars
    with open(os.path.join(z, "histograms.csv")) as f:
        rows = [line.split(",") for line in f.read().splitlines()[1:]]
    for name in ("m", "F_lat", "max_height"):
        bars = figures[f"sens_hist_{name}"].axes[0].patches
        mine = [r for r in rows if r[0] == name]
        assert [b.get_height() for b in bars] == [float(r[4]) for r in mine]
        assert [b.get_x() for b in bars] == [float(r[2]) for r in mine]
    with open(os.path.join(z, "summary.json")) as f:
        params = json.load(f)["parameters"]
    bars = figures["sens_sobol"].axes[0].patches
    names = list(params)
    assert [b.get_height() for b in bars] == [params[n][k] for k in ("S1", "ST") for n in names]


def test_sensitivity_histograms_from_samples_count_the_a_and_b_rows(tmp_path, figures):
    d = tmp_path / "s"
    d.mkdir()
    rng = np.random.default_rng(1)
    lines = ["sample,matrix,m,h,max_height"]
    values = []
    for j in range(40):
        for mat in ("A", "B", "AB_m", "AB_h"):
            row = (rng.uniform(400, 2000), rng.uniform(5, 15), rng.uniform(0, 900))
            lines.append(f"{j},{mat}," + ",".join(f"{v:.4f}" for v in row))
            if mat in ("A", "B"):
                values.append(float(f"{row[0]:.4f}"))
    (d / "samples.csv").write_text("\n".join(lines) + "\n")
    assert_pngs(plot.plot_sensitivity(str(d), str(tmp_path / "o")), tmp_path / "o", 3)
    bars = figures["s_hist_m"].axes[0].patches
    counts, edges = np.histogram(values, bins=20)
    assert [b.get_height() for b in bars] == counts.tolist() and sum(counts) == 80


def _cli(*args, cwd=None, pre=""):
    code = pre + "import sys, runpy; sys.argv[0] = 'rocketgym.plot'; runpy.run_module('rocketgym.plot', run_name='__main__')"
    return subprocess.run([sys.executable, "-c", code, *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_the_cli_writes_every_figure_and_prints_their_paths(tmp_path):
    r = subprocess.run([sys.executable, "-m", "rocketgym.plot", "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "--out" in r.stdout and "sensitivity" in r.stdout
    s = write_simulate(str(tmp_path / "a.csv"))
    t = write_train(str(tmp_path / "run"))
    z = write_sensitivity(str(tmp_path / "sens"))
    c = write_compare(str(tmp_path / "c.csv"))
    out = tmp_path / "figs"
    r = subprocess.run([sys.executable, "-m", "rocketgym.plot", s, t, z, c, "--out", str(out)], capture_output=True,
                       text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    printed = r.stdout.split()
    assert_pngs(printed, out, 6 + 1 + 6 + 4)
    assert sorted(os.listdir(out)) == sorted(os.path.basename(p) for p in printed)


DAMAGED = ("not_utf8", "nul_byte", "empty", "no_return_column", "cut_summary", "summary_not_utf8", "summary_a_list",
           "parameters_a_list", "sobol_not_a_number", "ci_not_a_number", "hist_no_count", "cut_gzip", "bad_gzip",
           "late_non_utf8", "unknown_kind")


def _damaged(tmp_path):
    """{name: path} of damaged inputs, each of another kind of damage."""
    cases = {}

    def run(name, progress, summary=None):
        d = tmp_path / name
        d.mkdir()
        (d / "progress.csv").write_bytes(progress)
        if summary is not None:
            (d / "summary.json").write_bytes(summary)
        cases[name] = d

    def sens(name, summary, hist=b"variable,bin,lo,hi,count\nm,0,0,1,3\n"):
        d = tmp_path / name
        d.mkdir()
        (d / "histograms.csv").write_bytes(hist)
        (d / "summary.json").write_bytes(summary)
        cases[name] = d

    run("not_utf8", b"episode,return\n1,\xff\xfe\n")
    run("nul_byte", b"episode,return\n1,2\x00\n")
    run("empty", b"")
    run("no_return_column", b"episode,bound\n1,2\n")
    run("cut_summary", b"episode,return\n1,2\n", b'{"baselines": ')
    run("summary_not_utf8", b"episode,return\n1,2\n", b"\xff")
    run("summary_a_list", b"episode,return\n1,2\n", b"[1, 2]")
    sens("parameters_a_list", b'{"parameters": [1, 2]}')
    sens("sobol_not_a_number", b'{"parameters": {"m": {"S1": "x", "ST": 1}}}')
    sens("ci_not_a_number", b'{"parameters": {"m": {"S1": 0.1, "ST": 0.2, "S1_ci": ["a", 1], "ST_ci": [0, 1]}}}')
    sens("hist_no_count", b"{}", b"variable,bin,lo,hi\nm,0,0,1\n")
    whole = gzip.compress(("t,x,y,z,ax\n" + "0,1,2,3,4\n" * 2000).encode())
    (tmp_path / "cut.csv.gz").write_bytes(whole[: len(whole) // 2])
    cases["cut_gzip"] = tmp_path / "cut.csv.gz"
    (tmp_path / "bad.csv.gz").write_bytes(b"\x1f\x8b" + b"garbage" * 10)
    cases["bad_gzip"] = tmp_path / "bad.csv.gz"
    (tmp_path / "late.csv").write_bytes(b"t,x,y,z,ax\n" + b"0,1,2,3,4\n" * 2000 + b"1,\xff,2,3,4\n")
    cases["late_non_utf8"] = tmp_path / "late.csv"
    (tmp_path / "nothing.csv").write_text("q,r\n")
    cases["unknown_kind"] = tmp_path / "nothing.csv"
    assert set(cases) == set(DAMAGED)
    return cases


@pytest.mark.parametrize("name", DAMAGED)
def test_a_damaged_input_makes_main_return_2_with_one_clear_line(tmp_path, capsys, name):
    path = _damaged(tmp_path)[name]
    assert plot.main([str(path), "--out", str(tmp_path / "out")]) == 2  # no exception escapes
    out, err = capsys.readouterr()
    lines = err.splitlines()
    assert out == "" and len(lines) == 1 and lines[0].startswith("rocketgym.plot: "), err
    assert os.path.basename(str(path)) in lines[0], lines[0]


def test_the_cli_on_a_damaged_run_exits_2_with_one_line_and_no_traceback(tmp_path):
    path = _damaged(tmp_path)["not_utf8"]
    r = subprocess.run([sys.executable, "-m", "rocketgym.plot", str(path)], capture_output=True, text=True,
                       timeout=60, cwd=tmp_path)
    assert r.returncode == 2 and r.stdout == ""
    assert r.stderr.count("\n") == 1 and r.stderr.startswith(f"rocketgym.plot: {path}/progress.csv: cannot read:")


def test_without_matplotlib_the_cli_says_how_to_install_it(tmp_path):
    s = write_simulate(str(tmp_path / "a.csv"))
    r = _cli(s, "--out", str(tmp_path / "o"), pre="import sys; sys.modules['matplotlib'] = None; ")
    assert r.returncode == 1 and "Traceback" not in r.stderr
    assert r.stderr.strip() == r.stderr.strip().splitlines()[0] and "rocketgym[plot]" in r.stderr
    assert not (tmp_path / "o").exists()

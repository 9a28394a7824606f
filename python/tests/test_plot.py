"""python3 -m rocketgym.plot: detection and PNG output for every input kind."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from helpers import subprocess_env
from rocketgym import plot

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
        f.write("episode,bound,return,success,max_altitude,epsilon_or_iteration" + (",wall_time\n" if extra else "\n"))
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


def assert_pngs(paths, out_dir, count):
    assert len(paths) == count, paths
    for p in paths:
        assert os.path.dirname(os.path.abspath(p)) == os.path.abspath(out_dir)
        assert os.path.getsize(p) > 1000
        with open(p, "rb") as f:
            assert f.read(8) == PNG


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
    with pytest.raises(plot.PlotError):
        plot.detect(str(other))
    with pytest.raises(plot.PlotError):
        plot.detect(str(tmp_path / "missing.csv"))
    with pytest.raises(plot.PlotError):
        plot.detect(str(tmp_path))


def test_simulate_figures(tmp_path):
    out = tmp_path / "out"
    s = write_simulate(str(tmp_path / "flight.csv"))
    assert_pngs(plot.plot_simulate(s, str(out)), out, 6)
    names = sorted(os.listdir(out))
    assert names == sorted(f"flight_{n}.png" for n in ("x_t", "y_t", "z_t", "ax_t", "y_x", "z_x"))
    s2 = write_simulate(str(tmp_path / "other.csv"), engines="M1D+T1")
    assert_pngs(plot.plot_paths([s, s2], str(tmp_path / "ov"), overlay=True), tmp_path / "ov", 6)


def test_gzipped_simulate(tmp_path):
    import gzip

    s = write_simulate(str(tmp_path / "f.csv"))
    with open(s, "rb") as f, gzip.open(str(tmp_path / "g.csv.gz"), "wb") as g:
        g.write(f.read())
    assert_pngs(plot.plot_paths([str(tmp_path / "g.csv.gz")], str(tmp_path / "o")), tmp_path / "o", 6)


def test_compare_figures(tmp_path):
    c = write_compare(str(tmp_path / "cmp.csv"))
    assert_pngs(plot.plot_compare(c, str(tmp_path / "o")), tmp_path / "o", 4)


@pytest.mark.parametrize("extra", [True, False])
def test_train_figures(tmp_path, extra):
    t = write_train(str(tmp_path / "run"), extra=extra)
    assert_pngs(plot.plot_train(t, str(tmp_path / "o")), tmp_path / "o", 1)
    os.remove(os.path.join(t, "summary.json"))  # baselines are optional
    assert_pngs(plot.plot_train(t, str(tmp_path / "o2"), window=10), tmp_path / "o2", 1)


def test_train_minimal_columns(tmp_path):
    d = tmp_path / "r"
    d.mkdir()
    (d / "progress.csv").write_text("return\n1\n2\n3\n")
    assert_pngs(plot.plot_train(str(d), str(tmp_path / "o")), tmp_path / "o", 1)


def test_sensitivity_figures(tmp_path):
    z = write_sensitivity(str(tmp_path / "sens"))
    paths = plot.plot_sensitivity(z, str(tmp_path / "o"))
    assert_pngs(paths, tmp_path / "o", 6)  # 4 parameters, the objective, the Sobol bars
    assert any(p.endswith("sens_sobol.png") for p in paths)
    assert any(p.endswith("sens_hist_max_height.png") for p in paths)


def test_sensitivity_from_samples(tmp_path):
    d = tmp_path / "s"
    d.mkdir()
    rng = np.random.default_rng(1)
    lines = ["sample,matrix,m,h,max_height"]
    for j in range(40):
        for mat in ("A", "B", "AB_m", "AB_h"):
            lines.append(f"{j},{mat},{rng.uniform(400, 2000):.4f},{rng.uniform(5, 15):.4f},{rng.uniform(0, 900):.4f}")
    (d / "samples.csv").write_text("\n".join(lines) + "\n")
    assert_pngs(plot.plot_sensitivity(str(d), str(tmp_path / "o")), tmp_path / "o", 3)


def _cli(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "rocketgym.plot", *args], env=subprocess_env(), cwd=cwd,
                          capture_output=True, text=True, timeout=120)


def test_cli(tmp_path):
    r = _cli("--help")
    assert r.returncode == 0 and "--out" in r.stdout and "sensitivity" in r.stdout
    s = write_simulate(str(tmp_path / "a.csv"))
    t = write_train(str(tmp_path / "run"))
    z = write_sensitivity(str(tmp_path / "sens"))
    c = write_compare(str(tmp_path / "c.csv"))
    out = tmp_path / "figs"
    r = _cli(s, t, z, c, "--out", str(out))
    assert r.returncode == 0, r.stderr
    printed = r.stdout.split()
    assert len(printed) == 6 + 1 + 6 + 4
    assert_pngs(printed, out, 17)
    bad = tmp_path / "bad.csv"
    bad.write_text("q,r\n")
    r = _cli(str(bad), "--out", str(out))
    assert r.returncode == 2 and "rocketgym.plot:" in r.stderr


def test_real_tool_output(tmp_path, bin_dir):
    """The plots of real simulate and linearize --compare output, when the tools are built."""
    sim = os.path.join(bin_dir or "", "simulate")
    lin = os.path.join(bin_dir or "", "linearize")
    if not (bin_dir and os.path.exists(sim) and os.path.exists(lin)):
        pytest.skip("simulate/linearize not built next to the library")
    subprocess.run([sim, "--situation", "1", "--out", str(tmp_path / "sim1.csv")], check=True, capture_output=True)
    subprocess.run([lin, "--compare", "--out", str(tmp_path / "cmp.csv.gz")], check=True, capture_output=True)
    paths = plot.plot_paths([str(tmp_path / "sim1.csv"), str(tmp_path / "cmp.csv.gz")], str(tmp_path / "o"))
    assert_pngs(paths, tmp_path / "o", 10)

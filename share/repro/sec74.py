"""Section 7.4 of the reproduction report: motion by curvature in 3-D (HKS 1998 Figs. 12-14 and
the step table).

    /usr/bin/python3 share/reproduce.py --only sec74 [--quick]

runs `section(runner, out_dir, quick) -> str` (Markdown) into share/report/sec74/. Every number
in the returned Markdown is measured here, by running the given runner executable:

  * fig12 (share/configs/fig12.toml: kappa-omega, N = 256, dt = 5e-4, SBDF4, exponential
    filter, to t = 1.4): L, kappa, closure, writhe; its wall time (run.json and the whole
    process, best of 3 unless quick); L(0.5), L(1.0) against cartesian-rk4 with the
    equal-arclength tangential velocity at N = 256 (and, unless quick, N = 512 at dt/2);
  * fig13 (kappa at t = 1.015 with dt = 0.00125 and 0.01) and min kappa(t) near t = 1.013;
  * fig14 (kappa1, kappa2 at t = 1.02, dt = 0.01) with their spectral tails;
  * the Frenet (kappa-tau-L) formulation at N = 256 for several dt: where and why it stops,
    and (unless quick) with its detector relaxed at N = 256, 512, 1024;
  * the step table: `runner scan-dt` (share/docs/stability.md) for kappa-omega and for explicit
    RK4 on the points, N = 128, 256, 512, to t = 1.0, one definition for both (the run
    reaches t = 1.0 with no blow-up detected and L, kappa_max agree with a dt/8 reference of the
    same method to 1e-3); unless quick also the largest dt the blow-up detector alone accepts
    (tolerance 1e6); and the paper's literal X_t = kappa N (no tangential velocity) at the
    paper's explicit dt, with and without the filter.

Figures (share/plot/plot3d.py, run with /usr/bin/python3 for numpy/matplotlib) and section.md
are written into out_dir; the Markdown links them by file name. Runs go to <repo>/runs/sec74/
(git-ignored) and are read with strand.load (numpy).
Full: ~6 min on the 2-core machine; quick: ~1 min.
"""
import cmath
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import load, ratio_verdict, runner_env, shape_error, strand  # noqa: E402
import figures  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
CONFIGS = os.path.join(REPO, "share", "configs")
PLOT = os.path.join(REPO, "share", "plot", "plot3d.py")
WORK = os.path.join(REPO, "runs", "sec74")
PY = "/usr/bin/python3" if os.path.exists("/usr/bin/python3") else sys.executable
CARTESIAN = ["model.formulation=cartesian-rk4", "time.scheme=rk4"]
# Paper, Sec. 7.4 table: N -> (explicit RK4 on (x, y, z), kappa1-kappa2-omega-L).
PAPER_TABLE = {128: (0.000125, 0.075), 256: (0.00003125, 0.0375), 512: (0.00000625, 0.0200)}
PAPER_FRENET = 1.015


def _run(runner, name, config, sets, timed=False):
    """Run curvature3d with a config and overrides into WORK/name; run.json plus diagnostics."""
    out = os.path.join(WORK, name)
    shutil.rmtree(out, ignore_errors=True)
    cmd = [runner, "--model", "curvature3d", "--config", os.path.join(CONFIGS, config), "--output", out, "--overwrite", "--quiet"]
    for s in sets:
        cmd += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=runner_env(), capture_output=True, text=True)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    run, diag = load(out)
    return dict(run.meta, dir=out, rc=p.returncode, sets=sets, cmd=cmd, process_wall=wall,
                process_cpu=(after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime),
                diag=diag)


def _scan(runner, name, config, sets, extra):
    js = os.path.join(WORK, name + ".json")
    cmd = [runner, "scan-dt", "--model", "curvature3d", "--config", os.path.join(CONFIGS, config), "--json", js,
           "--quiet"] + extra
    for s in sets:
        cmd += ["--set", s]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, env=runner_env(), capture_output=True, text=True)
    if p.returncode not in (0, 3):
        raise RuntimeError(f"{' '.join(cmd)} failed ({p.returncode}): {p.stderr.strip()}")
    with open(js) as f:
        out = json.load(f)
    out["seconds"] = time.perf_counter() - t0
    out["cmd"] = cmd
    return out


def _plot(*args):
    p = subprocess.run([PY, PLOT, *args], capture_output=True, text=True)
    if p.returncode != 0:
        raise RuntimeError(f"plot3d.py {' '.join(args)} failed: {p.stderr.strip()}")


def _at(diag, t):
    return min(diag, key=lambda r: abs(r["t"] - t))


def _e(x, digits=2):
    if x is None or (isinstance(x, float) and (math.isnan(x) or math.isinf(x))):
        return "—"
    return f"{x:.{digits}e}"


def _g(x, digits=4):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "—"
    return f"{x:.{digits}g}"


def _snapshot(run_dir):
    """The last snapshot's columns, as lists (for the pure-Python spectral helpers below)."""
    return {k: v.tolist() for k, v in strand.load(run_dir).snapshots[-1].columns.items()}


def _tail(values):
    """Spectral tail fraction (modes above 3N/8 over the whole amplitude), as the kernel's tail_fraction."""
    n = len(values)
    m = n // 2 + 1
    spec = [sum(v * cmath.exp(-2j * math.pi * k * j / n) for j, v in enumerate(values)) / n for k in range(m)]
    start = (3 * (m - 1)) // 4
    total = sum(abs(c) ** 2 for c in spec) + 1e-20
    return math.sqrt(sum(abs(c) ** 2 for c in spec[start:]) / total)


def _dft(values):
    n = len(values)
    return [sum(v * cmath.exp(-2j * math.pi * k * j / n) for j, v in enumerate(values)) / n for k in range(n // 2 + 1)]


def _derivative(values):
    """d/d(grid index * 2 pi / N) of a periodic sample, spectrally (pure Python)."""
    n = len(values)
    spec = _dft(values)
    out = []
    for j in range(n):
        acc = 0.0
        for k in range(1, n // 2):
            acc += 2.0 * (1j * k * spec[k] * cmath.exp(2j * math.pi * k * j / n)).real
        out.append(acc)
    return out


def _torsion_tail_crossing(run_dir, t_lo, t_hi, limit=0.01):
    """First snapshot time in [t_lo, t_hi] at which the exact torsion of the kappa-omega solution,
    tau = omega + (kappa2 kappa1_s - kappa1 kappa2_s) / kappa^2, has a spectral tail above limit."""
    snaps = strand.load(run_dir).snapshots
    for i, t in enumerate(snaps.times.tolist()):
        if t < t_lo - 1e-12 or t > t_hi + 1e-12:
            continue
        fields = snaps[i].columns
        k1, k2, w = (fields[c].tolist() for c in ("kappa1", "kappa2", "omega"))
        d1, d2 = _derivative(k1), _derivative(k2)  # the common 1/s_alpha factor cancels in the tail
        tau = [wi + (b * da - a * db) / (a * a + b * b) for wi, a, b, da, db in zip(w, k1, k2, d1, d2)]
        if _tail(tau) > limit:
            return t
    return float("nan")


def _cause(msg):
    if not msg:
        return "—"
    m = msg.split("; keeping")[0]
    if "torsion is no longer resolved" in m:
        return "torsion unresolved (tail > frenet_tail_limit)"
    if "curvature reached zero" in m:
        return "kappa reached zero"
    if "spectral tail grew" in m:
        return "spectral tail (run.tail_limit)"
    if "closure residual" in m:
        return "closure residual (run.closure_limit)"
    return m[:80]


def _first_failure(scan):
    bad = [t for t in scan["trials"] if not t["stable"]]
    if not bad:
        return "none unstable"
    msg = min(bad, key=lambda t: t["dt"])["message"].split("; keeping")[0]
    m = re.match(r"bounded, but differs from the reference by (\S+) in (.+) at t = (\S+) \(", msg)
    if m:
        return f"accuracy ({m.group(2)} off by {m.group(1)} at t = {m.group(3)})"
    if "blew up" in msg:
        return "blow-up at t = " + msg.split("at t = ")[1].split(" ")[0] + ": " + _cause(msg.split("): ", 1)[-1])
    return msg[:100]


READINGS = (("ko", "strand's"), ("ko_end", "t_end only"), ("ko_bounded", "bounded"), ("ko_closure1", "closure <= 1"),
            ("ko_finite", "finite only"))


def _bracket(row, paper):
    """Between which two readings of "stable" (READINGS, strict to loose) the paper's dt lies."""
    below = [(k, lab) for k, lab in READINGS if row[k]["dt_max"] < paper / 1.25]
    above = [(k, lab) for k, lab in READINGS if row[k]["dt_max"] >= paper / 1.25]
    if not below:
        return f"agrees with strand's ({ratio_verdict(row['ko']['dt_max'], paper, 1.25)})"
    if not above:
        return f"**looser than every reading** (finite only: {_g(row['ko_finite']['dt_max'])})"
    k, lab = above[0]
    return (f"**differs** from strand's; the first reading to reach it (within 25 %) is \"{lab}\" "
            f"({_g(row[k]['dt_max'])}), the last short of it \"{below[-1][1]}\" ({_g(row[below[-1][0]]['dt_max'])})")


def _frenet_verdict(r):
    """The paper's Frenet run breaks down at t = 1.015: ours within 0.02 of it agrees."""
    off = r["t_reached"] - PAPER_FRENET
    return "agrees" if abs(off) <= 0.02 else f"**differs** ({off:+.3g})"


# fig12's spatial convergence: N against the finest run (its N a multiple of every other), at one
# small fixed dt, no filter, at t = SPACE_T (smooth, before the curvature's near-zero near t = 1);
# quick: the three smallest against the fifth.
SPACE_NS, SPACE_REF, SPACE_DT, SPACE_T = (64, 96, 128, 192, 256, 384), 768, 1.25e-4, 0.5


def _spatial(runner, out_dir, quick):
    ns, ref = (SPACE_NS[:3], SPACE_NS[5]) if quick else (SPACE_NS, SPACE_REF)
    sets = [f"time.dt={SPACE_DT}", "filter.kind=none", f"time.t_end={SPACE_T}", f"output.every={SPACE_T}"]
    done = {}
    for n in ns + (ref,):
        r = _run(runner, f"space_fig12_{n}", "fig12.toml", [f"grid.N={n}"] + sets)
        done[n] = r if r["rc"] == 0 and abs(r["diag"][-1]["t"] - SPACE_T) < 1e-12 else None
    ok = [n for n in ns if done[n] and done[ref]]
    series = {"L": [(n, abs(done[n]["diag"][-1]["L"] / done[ref]["diag"][-1]["L"] - 1) if n in ok else None)
                    for n in ns],
              "shape": [(n, shape_error(done[n]["dir"], done[ref]["dir"]) if n in ok else None) for n in ns]}
    return ("### Spatial convergence: fig12 (error against N)\n\n"
            f"`share/configs/fig12.toml` (kappa-omega, SBDF4) without the filter at dt = {SPACE_DT:g} for every N, "
            f"to t = {SPACE_T:g}, against the run at N = {ref}: |L/L_ref - 1| and the shape, max_i |X_i - X_ref(a_i)| "
            "/ R_ref (scan-dt's shape test; kappa_max, a maximum over the nodes, does not converge spectrally). "
            "N = 48 and below stop unfiltered on the closure limit. The paper prints no spatial convergence study.\n\n"
            + figures.spatial_convergence(out_dir, "space_fig12", f"fig12 at t = {SPACE_T:g}: error against N", series,
                                        1e-10))


def section(runner: str, out_dir: str, quick: bool) -> str:
    runner = os.path.abspath(runner)
    os.makedirs(out_dir, exist_ok=True)
    os.makedirs(WORK, exist_ok=True)
    md = []

    # ---- fig12 ---------------------------------------------------------------------------
    fig12 = _run(runner, "fig12", "fig12.toml", [])
    timings = [fig12] + [_run(runner, f"fig12_t{i}", "fig12.toml", []) for i in range(1 if quick else 2)]
    best_wall = min(r["wall_seconds"] for r in timings)
    best_proc = min(r["process_wall"] for r in timings)
    best_cpu = min(r["process_cpu"] for r in timings)
    d12 = fig12["diag"]
    closure_max = max(r["closure"] for r in d12)
    refs = [("N = 256, dt = 2.5e-5", _run(runner, "fig12_cart256", "fig12.toml",
                                          CARTESIAN + ["model.tangential=arclength", "time.dt=2.5e-5",
                                                       "time.t_end=1.0", "output.every=0.5"]))]
    if not quick:
        refs.append(("N = 512, dt = 1.25e-5", _run(runner, "fig12_cart512", "fig12.toml",
                                                   CARTESIAN + ["model.tangential=arclength", "grid.N=512",
                                                                "time.dt=1.25e-5", "time.t_end=1.0",
                                                                "output.every=0.5"])))
    _plot(fig12["dir"])
    shutil.copy(os.path.join(fig12["dir"], "figures", "curves3d.png"), os.path.join(out_dir, "fig12_curves.png"))
    shutil.copy(os.path.join(fig12["dir"], "figures", "kappa.png"), os.path.join(out_dir, "fig12_kappa_t1.4.png"))
    end = d12[-1]
    md.append("## 7.4 Motion by curvature in 3-D (`curvature3d`)\n")
    md.append("### Fig. 12: the curve X(a) = (sin 2a, cos a, sin a + 2 cos 2a)\n")
    md.append("`runner --model curvature3d --config share/configs/fig12.toml` (kappa1-kappa2-omega-L, N = 256, "
              "dt = 0.0005, SBDF4 with the exponential filter exp(-10 (2|k|/N)^25), to t = 1.4).\n")
    done12 = fig12["status"] == "completed"
    roundness = (end["kappa_max"] - end["kappa_min"]) / end["kappa_max"]
    md.append("| quantity | paper | ours | verdict |\n|---|---|---|---|")
    md.append(f"| reaches t = 1.4 | yes (relaxes to a circle, shrinks towards a point) | "
              f"{'yes' if done12 else 'NO: ' + fig12['message']} (t = {end['t']:.4g}, "
              f"L = {end['L']:.4g}, kappa in [{end['kappa_min']:.4g}, {end['kappa_max']:.4g}]) | "
              f"{'agrees' if done12 and roundness < 0.05 else '**differs**'} (kappa varies by {roundness:.1%}: "
              f"{'a circle' if roundness < 0.05 else 'not yet a circle'}) |")
    md.append(f"| max closure residual, t in [0, 1.4] | not printed (the issue's target 1e-8) | {_e(closure_max)} "
              f"(at t <= 1.3: {_e(max(r['closure'] for r in d12 if r['t'] <= 1.3 + 1e-9))}) | "
              f"{'target met' if closure_max <= 1e-8 else '**target missed**'} |")
    md.append(f"| writhe, t = 0 -> 1.4 | not printed | {d12[0]['writhe']:.6f} -> {end['writhe']:.2e} | "
              f"{'planar at the end (0 for a circle)' if abs(end['writhe']) < 1e-3 else 'not planar'} |")
    md.append(f"| wall time (run.json wall_seconds / whole process / process CPU), best of {len(timings)} | "
              f"not printed (the issue's target < 0.5 s) | {best_wall:.3f} s / {best_proc:.3f} s / {best_cpu:.3f} s | "
              f"{'target met' if best_proc < 0.5 else '**target missed**'} |")
    md.append("")
    md.append("L(t) against explicit RK4 on the points with the equal-arclength tangential velocity "
              "(`model.formulation=cartesian-rk4 model.tangential=arclength`), refined:\n")
    md.append("| t | paper | L kappa-omega | " + " | ".join(f"L cartesian {lab}" for lab, _ in refs) +
              " | relative difference (vs finest) | cartesian refinement change | verdict |")
    md.append("|---|---|---|" + "---|" * len(refs) + "---|---|---|")
    for t in (0.5, 1.0):
        lk = _at(d12, t)["L"]
        lc = [_at(r["diag"], t)["L"] for _, r in refs]
        change = abs(lc[-1] - lc[0]) / lc[-1] if len(lc) > 1 else float("nan")
        diff = abs(lk - lc[-1]) / lc[-1]
        md.append(f"| {t} | not printed | {lk:.12f} | " + " | ".join(f"{x:.12f}" for x in lc) +
                  f" | {_e(diff)} (target 1e-6) | {_e(change)} (target < 1e-8) | "
                  f"{'the two methods agree' if diff <= 1e-6 else '**they differ**'} |")
    md.append("\n![fig12 snapshots](fig12_curves.png)\n\n![kappa at t = 1.4](fig12_kappa_t1.4.png)\n")

    # ---- fig13 / fig14 ---------------------------------------------------------------------
    f13a = _run(runner, "fig13a", "fig13.toml", [])
    f13b = _run(runner, "fig13b", "fig13.toml", ["time.dt=0.01", "run.closure_limit=0.05"])
    # dt = 0.01 cannot land on t = 1.015 (it ends at 1.02): the two are compared at t = 1.01, a
    # step of both and a snapshot of both (every 0.005).
    T13 = 1.01
    at13 = [strand.load(r["dir"]).snapshots.at(T13) for r in (f13a, f13b)]
    assert all(abs(snap.t - T13) < 1e-9 for snap in at13), [snap.t for snap in at13]
    ka, kb = (list(snap.columns["kappa"]) for snap in at13)
    fine = f13a if quick else _run(runner, "kmin", "fig13.toml",
                                   ["time.dt=0.0005", "time.t_end=1.02", "output.every=0.0005"])
    # The paper's Fig. 13 (its caption): kappa from kappa-tau-L (Frenet) against kappa1-kappa2-omega-L
    # at one time, the Frenet run's last good snapshot (it stops before t = 1.015), the same dt
    # and snapshot grid as `fine`.
    f13f = _run(runner, "fig13f", "fig13.toml", ["model.formulation=frenet", f"time.dt={fine['dt']!r}",
                                                  "time.t_end=1.02", f"output.every={fine['dt']!r}"])
    frenet_snaps, omega_snaps = (strand.load(r["dir"]).snapshots for r in (f13f, fine))
    # The last Frenet snapshot at a time the kappa-omega run also has (the run's final, last good
    # state may fall between them).
    frenet_last = next(frenet_snaps[i] for i in reversed(range(len(frenet_snaps)))
                       if abs(omega_snaps.at(frenet_snaps.times[i]).t - frenet_snaps.times[i]) < 1e-9)
    t13f = frenet_last.t
    omega_at = omega_snaps.at(t13f)
    dkf = max(abs(a - b) for a, b in zip(frenet_last.columns["kappa"], omega_at.columns["kappa"]))
    _plot("--overlay", os.path.join(out_dir, "fig13_kappa.png"), "kappa", "--at", repr(t13f),
          f13f["dir"] + "=kappa-tau-L (Frenet)", fine["dir"] + "=kappa1-kappa2-omega-L")
    _plot("--overlay", os.path.join(out_dir, "fig13_kappa_dt.png"), "kappa", "--at", repr(T13),
          f13a["dir"] + "=dt = 0.00125", f13b["dir"] + "=dt = 0.01")
    kmin = min(fine["diag"], key=lambda r: r["kappa_min"])
    f14 = _run(runner, "fig14", "fig14.toml", [])
    _plot(f14["dir"])
    shutil.copy(os.path.join(f14["dir"], "figures", "kappa.png"), os.path.join(out_dir, "fig14_kappa12.png"))
    s14 = _snapshot(f14["dir"])
    md.append(_spatial(runner, out_dir, quick))
    md.append("### Figs. 13, 14: past the near-zero of the curvature\n")
    dk = max(abs(a - b) for a, b in zip(ka, kb))
    tails14 = (_tail(s14["kappa1"]), _tail(s14["kappa2"]))
    md.append("| quantity | paper | ours | verdict |\n|---|---|---|---|")
    md.append(f"| min over s of kappa, smallest in time (kappa-omega, dt = {fine['dt']:g}) | 'nearly zero' near "
              f"t = 1.015 | {kmin['kappa_min']:.4f} at t = {kmin['t']:.4f} | "
              f"{'agrees' if kmin['kappa_min'] < 0.1 and abs(kmin['t'] - 1.015) < 0.01 else '**differs**'} "
              "(below 0.1 within 0.01 of t = 1.015) |")
    md.append(f"| Fig. 13 (its caption): kappa from kappa-tau-L against kappa1-kappa2-omega-L at t = {t13f:.5g} (the "
              f"Frenet run's last good snapshot, dt = {fine['dt']:g}) | the two agree | max difference {_e(dkf)} "
              f"(max kappa {max(omega_at.columns['kappa']):.4f}) | "
              f"{'agrees' if dkf < 0.05 * max(omega_at.columns['kappa']) else '**differs**'} "
              "(within 5 % of max kappa: the same curve at plot scale) |")
    md.append(f"| Fig. 13 (its text): kappa at t = {T13:g}, dt = 0.00125 vs 0.01 (dt = 0.01 has no step at 1.015) | "
              f"the two agree | max difference {_e(dk)} (max kappa {max(ka):.4f}); closure at dt = 0.01: "
              f"{_e(f13b['diag'][-1]['closure'])} | {'agrees' if dk < 0.05 * max(ka) else '**differs**'} "
              "(within 5 % of max kappa: the same curve at plot scale) |")
    md.append(f"| Fig. 14: kappa1, kappa2 at t = 1.02 (dt = 0.01) | smooth | reached t = {f14['t_reached']:.4g}; "
              f"spectral tails {_e(tails14[0])}, {_e(tails14[1])} (modes > 3N/8) | "
              f"{'agrees' if f14['t_reached'] >= 1.02 - 1e-9 and max(tails14) < 1e-6 else '**differs**'} "
              "(tails below 1e-6) |")
    md.append(f"\n![Fig. 13: kappa-tau-L against kappa1-kappa2-omega-L at t = {t13f:.5g}](fig13_kappa.png)\n\n"
              f"![Fig. 13's text: kappa at t = {T13:g}, dt = 0.00125 and 0.01](fig13_kappa_dt.png)\n\n"
              "![Fig. 14: kappa1, kappa2 at t = 1.02](fig14_kappa12.png)\n")

    # ---- Frenet --------------------------------------------------------------------------
    dts = [0.005, 0.00125] if quick else [0.01, 0.005, 0.0025, 0.00125, 0.0005, 0.00025]
    frenet = [_run(runner, f"frenet_{dt:g}", "fig13.toml",
                   ["model.formulation=frenet", f"time.dt={dt}", "time.t_end=1.02", f"output.every={dt}"])
              for dt in dts]
    md.append("### The Frenet (kappa-tau-L) formulation, N = 256\n")
    md.append("Stops by its own breakdown detection (exit code 3): when kappa reaches zero, or when the "
              "torsion's spectral tail (modes > 3N/8) passes `model.frenet_tail_limit` = 1 % (or the kernel's "
              "generic 5 % limit, or the closure limit 1e-3).\n")
    md.append("| dt | paper: breaks down at | ours: last good t | exit | cause | verdict |\n|---|---|---|---|---|---|")
    for dt, r in zip(dts, frenet):
        md.append(f"| {dt:g} | {PAPER_FRENET} | {r['t_reached']:.5g} | {r['rc']} | {_cause(r['message'])} | "
                  f"{_frenet_verdict(r)} |")
    if not quick:
        cross = _torsion_tail_crossing(fine["dir"], 0.995, 1.005)
        md.append(f"\nThe exact torsion of the kappa-omega solution at N = 256, tau = omega + (kappa2 kappa1_s - "
                  f"kappa1 kappa2_s) / kappa^2, first has a spectral tail above 1 % at t = {cross:.4g}: the "
                  f"Frenet run stops where tau is no longer representable on the grid, well before min kappa "
                  f"({kmin['kappa_min']:.3f}) is reached at t = {kmin['t']:.4g}.")
        relaxed = [(n, _run(runner, f"frenet_free_{n}", "fig13.toml",
                            ["model.formulation=frenet", f"grid.N={n}", "time.dt=0.0005", "time.t_end=1.02",
                             "output.every=0.0005", "model.frenet_tail_limit=1", "run.tail_limit=1",
                             "run.closure_limit=1"]))
                   for n in (256, 512, 1024)]
        md.append("\nWith every resolution check relaxed (`model.frenet_tail_limit=1 run.tail_limit=1 "
                  "run.closure_limit=1`, dt = 0.0005), the Frenet run continues until its kappa crosses zero:\n")
        md.append("| N | paper | ours: last good t | cause | verdict |\n|---|---|---|---|---|")
        for n, r in relaxed:
            md.append(f"| {n} | {PAPER_FRENET} (N = 256) | {r['t_reached']:.5g} | {_cause(r['message'])} | "
                      f"{_frenet_verdict(r)} |")
    md.append("")

    # ---- step table ----------------------------------------------------------------------
    ns = [128, 256] if quick else [128, 256, 512]
    res = ["--resolution", "0.1" if quick else "0.02"]
    ko_sets = ["run.closure_limit=0.05"]  # the closure residual is an accuracy measure; judged via L, kappa_max
    start_ko = {128: 0.008, 256: 0.008, 512: 0.008}
    start_ca = {128: 6e-4, 256: 1.5e-4, 512: 4e-5}
    # The paper does not define "stable". Looser readings than strand's, from strict to loose:
    # the earlier end-only test, the driver's blow-up detector alone, and a finite run alone.
    looser = {"end": ["--end-only"], "bounded": ["--tolerance", "1e6"]}
    free = ["run.closure_limit=1e9", "run.tail_limit=1"]  # no closure or spectral-tail check
    table = {}
    for n in ns:
        ko = _scan(runner, f"scan_ko_{n}", "table74.toml", ko_sets + [f"grid.N={n}", f"time.dt={start_ko[n]}"], res)
        ca = _scan(runner, f"scan_ca_{n}", "table74.toml",
                   CARTESIAN + ["model.tangential=arclength", f"grid.N={n}", f"time.dt={start_ca[n]}"], res)
        row = {"ko": ko, "ca": ca}
        if not quick:
            for key, extra in looser.items():
                row["ko_" + key] = _scan(runner, f"scan_ko_{n}_{key}", "table74.toml",
                                         ko_sets + [f"grid.N={n}", f"time.dt={2 * ko['dt_max']}"], res + extra)
            row["ko_closure1"] = _scan(runner, f"scan_ko_{n}_closure1", "table74.toml",
                                       ["run.closure_limit=1", f"grid.N={n}", f"time.dt={2 * ko['dt_max']}"],
                                       res + looser["bounded"])
            row["ko_finite"] = _scan(runner, f"scan_ko_{n}_finite", "table74.toml",
                                     free + [f"grid.N={n}", f"time.dt={2 * ko['dt_max']}"], res + looser["bounded"])
            row["ca_bounded"] = _scan(runner, f"scan_ca_{n}_bounded", "table74.toml",
                                      CARTESIAN + ["model.tangential=arclength", f"grid.N={n}",
                                                   f"time.dt={ca['dt_max']}"], res + looser["bounded"])
        table[n] = row
    md.append("### Step table: largest stable fixed dt, fig12 curve, t = 0 -> 1.0\n")
    md.append("Definition (`runner scan-dt`, share/docs/stability.md), the same for both methods: the run at "
              "fixed dt reaches t = 1.0 with no blow-up detected (finite, no field's spectral tail above 5 % or "
              "twice its start, closure growth <= 0.05) and at every diagnostics row (t = 0.1, 0.2, ..., 1.0) its L, "
              "kappa_max and its points at equal alpha agree with a reference run of the same method at dt/8 to "
              "relative 1e-3; bisection to 2 %. kappa-omega: SBDF4 + "
              "exponential filter (table74.toml). Explicit: classical RK4 on (x, y, z) with spectral derivatives, "
              "the same filter, and the equal-arclength tangential velocity (`model.tangential=arclength`; why, "
              "below).\n")
    md.append("| N | paper explicit RK4 | ours explicit RK4 | verdict | paper kappa1-kappa2-omega-L | ours kappa-omega | "
              "verdict | paper ratio | ours ratio | what limits ours (kappa-omega / explicit) |")
    md.append("|---|---|---|---|---|---|---|---|---|---|")
    for n in ns:
        ko, ca = table[n]["ko"], table[n]["ca"]
        pe, pk = PAPER_TABLE[n]
        md.append(f"| {n} | {pe:g} | {_g(ca['dt_max'])} | {ratio_verdict(ca['dt_max'], pe)} | {pk:g} | "
                  f"{_g(ko['dt_max'])} | {ratio_verdict(ko['dt_max'], pk)} | {pk / pe:.0f} | "
                  f"{ko['dt_max'] / ca['dt_max']:.0f} | {_first_failure(ko)} / {_first_failure(ca)} |")
    md.append("")
    md.append("| ratio | paper explicit | ours explicit | paper kappa-omega | ours kappa-omega | verdict (kappa-omega "
              "halves with h: ratio in 1.6-2.5) |\n|---|---|---|---|---|---|")
    for a, b in zip(ns, ns[1:]):
        r_ko = table[a]['ko']['dt_max'] / table[b]['ko']['dt_max']
        md.append(f"| dt(N={a}) / dt(N={b}) | {PAPER_TABLE[a][0] / PAPER_TABLE[b][0]:.3g} | "
                  f"{table[a]['ca']['dt_max'] / table[b]['ca']['dt_max']:.3g} | "
                  f"{PAPER_TABLE[a][1] / PAPER_TABLE[b][1]:.3g} | {r_ko:.3g} | "
                  f"{'agrees' if 1.6 <= r_ko <= 2.5 else '**differs**: not proportional to h'} |")
    md.append("")
    md.append(figures.dt_max(out_dir, "dt_max_3d", [(lab, [os.path.join(WORK, f"scan_{k}_{n}.json") for n in ns])
                                                   for k, lab in (("ko", "kappa-omega"), ("ca", "explicit RK4"))],
                             [(lab, [(n, PAPER_TABLE[n][i]) for n in ns]) for i, lab in
                              ((1, "kappa-omega"), (0, "explicit RK4"))], "fig12 curve, t = 0 to 1.0"))
    if not quick:
        r0 = table[ns[0]]
        md.append(f"#### Why {_g(r0['ko']['dt_max'])} and not the paper's {PAPER_TABLE[ns[0]][1]:g} at N = {ns[0]}: "
                  "the same scans under looser readings of \"stable\"\n")
        md.append("The paper does not say what it calls stable. kappa-omega under five definitions, each looser "
                  "than the one before: strand's (every row, L, kappa_max and the points); the accuracy test at "
                  "t = 1.0 alone (`--end-only`, strand's earlier definition); the blow-up detector alone "
                  "(tolerance 10⁶: no accuracy requirement; closure growth <= 0.05 as configured); the same with a "
                  "closure growth up to 1 (`run.closure_limit=1`: the rebuilt curve may miss closing by its own "
                  "size); and a finite run alone (`run.closure_limit=1e9 run.tail_limit=1`: no closure or "
                  "spectral-tail check). \"next dt\": what rejects the smallest unstable trial; \"≥\": a single "
                  "step to t = 1.0 passes.\n")
        md.append("| N | paper | strand: every row | next dt | t_end only | bounded (detector) | next dt | closure <= 1 | "
                  "next dt | finite only | largest difference from the reference at the bounded dt_max | verdict |")
        md.append("|---|---|---|---|---|---|---|---|---|---|---|---|")
        for n in ns:
            r = table[n]
            best = [t for t in r["ko_bounded"]["trials"] if t["stable"] and abs(t["dt"] - r["ko_bounded"]["dt_max"]) < 1e-12]
            err = best[0]["difference"] if best else float("nan")
            fin = r["ko_finite"]
            md.append(f"| {n} | {PAPER_TABLE[n][1]:g} | {_g(r['ko']['dt_max'])} | {_first_failure(r['ko'])} | "
                      f"{_g(r['ko_end']['dt_max'])} | {_g(r['ko_bounded']['dt_max'])} | "
                      f"{_first_failure(r['ko_bounded'])} | {_g(r['ko_closure1']['dt_max'])} | "
                      f"{_first_failure(r['ko_closure1'])} | {'≥ ' if fin['dt_unstable'] is None else ''}"
                      f"{_g(fin['dt_max'])} | {_e(err)} | {_bracket(r, PAPER_TABLE[n][1])} |")
        md.append("")
        md.append("The explicit method, bounded only (tolerance 10⁶):\n")
        md.append("| N | paper explicit | ours explicit, bounded | verdict | ours ratio kappa-omega / explicit, bounded |")
        md.append("|---|---|---|---|---|")
        for n in ns:
            kb, cb = table[n]["ko_bounded"], table[n]["ca_bounded"]
            md.append(f"| {n} | {PAPER_TABLE[n][0]:g} | {_g(cb['dt_max'])} | {ratio_verdict(cb['dt_max'], PAPER_TABLE[n][0])} "
                      f"| {kb['dt_max'] / cb['dt_max']:.0f} |")
        md.append("")

    # ---- the paper's literal explicit method ------------------------------------------------
    literal_ns = [128] if quick else [128, 256, 512]
    literal = []
    ref_l = {n: table[n]["ko"]["reference"]["L"] for n in ns}
    for n in literal_ns:
        for filt in ("exponential", "none"):
            r = _run(runner, f"literal_{n}_{filt}", "table74.toml",
                     CARTESIAN + [f"grid.N={n}", f"time.dt={PAPER_TABLE[n][0]}", f"filter.kind={filt}",
                                  "output.every=0.1"])
            literal.append((n, filt, r))
    md.append("The paper's literal explicit method, X_t = kappa N with no tangential velocity "
              "(`model.tangential=none`), at the paper's explicit dt:\n")
    md.append("| N | dt | filter | paper | ours: reached t | L(t = 1.0) ours vs kappa-omega reference | cause | verdict |")
    md.append("|---|---|---|---|---|---|---|---|")
    for n, filt, r in literal:
        last = r["diag"][-1]
        lerr = abs(last["L"] - ref_l[n]) / ref_l[n] if abs(last["t"] - 1.0) < 1e-9 else float("nan")
        ok = r["rc"] == 0 and lerr <= 1e-3
        md.append(f"| {n} | {PAPER_TABLE[n][0]:g} | {filt} | stable to t = 1.0 | {r['t_reached']:.4g} | "
                  f"{_g(last['L'], 6) if abs(last['t'] - 1.0) < 1e-9 else '—'} vs {ref_l[n]:.6f} "
                  f"({_e(lerr)}) | {_cause(r['message']) if r['rc'] else 'completed'} | "
                  f"{'agrees' if ok else '**differs**'} |")
    md.append("")
    if not quick:
        n = ns[-1]
        r0 = table[ns[0]]
        b0 = [t for t in r0["ko_bounded"]["trials"] if t["stable"] and abs(t["dt"] - r0["ko_bounded"]["dt_max"]) < 1e-12]
        reading = _bracket(r0, PAPER_TABLE[ns[0]][1])
        md.append("**Reading the tables.** Under strand's definition the kappa-omega step is about the same at every "
                  f"N ({_g(r0['ko']['dt_max'])} at N = {ns[0]}, {_g(table[n]['ko']['dt_max'])} at N = {n}): it is "
                  "set by accuracy (SBDF4's time error on the way to t = 1.0, just before the curve's near-zero of "
                  "curvature), not by a stability constraint. The stiff diffusion is implicit, so the remaining "
                  "explicit terms (first derivatives with omega-dependent coefficients) only limit low wavenumbers, "
                  "independent of N; we do not see the paper's dt proportional to h at N = 128-512. Dropping the "
                  f"accuracy requirement, the driver's blow-up detector accepts {_g(r0['ko_bounded']['dt_max'])} at "
                  f"N = {ns[0]} (what stops larger steps: {_first_failure(r0['ko_bounded'])}), where its largest "
                  f"difference from the reference is {_e(b0[0]['difference'] if b0 else float('nan'))}; allowing a closure growth up to 1, {_g(r0['ko_closure1']['dt_max'])}; with no closure or "
                  f"spectral-tail check the run stays finite up to {_g(r0['ko_finite']['dt_max'])} (the intrinsic "
                  "variables' stiff part is implicit: nothing overflows; only the rebuilt curve stops closing). The "
                  f"paper's {PAPER_TABLE[ns[0]][1]:g}: {reading}. strand's number answers a stricter question: an "
                  "accurate run, not a finite one. The explicit step "
                  f"scales as h^2 (ratios {r0['ca']['dt_max'] / table[ns[1]]['ca']['dt_max']:.3g}, "
                  f"{table[ns[1]]['ca']['dt_max'] / table[n]['ca']['dt_max']:.3g}), as the paper's does, but is "
                  f"{table[n]['ca']['dt_max'] / PAPER_TABLE[n][0]:.1f}x the paper's at N = {n}, so the ratio at "
                  f"N = {n} is {table[n]['ko']['dt_max'] / table[n]['ca']['dt_max']:.0f}, not 3200. The explicit "
                  "runs here carry the equal-arclength tangential velocity: the paper's literal X_t = kappa N "
                  "clusters the points, and at the paper's own dt it either loses resolution before t = 1.0 "
                  "(filtered) or ends with a wrong curve (unfiltered; table above), for any dt, so it has no "
                  "stable step under this definition (the failure is spatial, not temporal). The paper's smaller "
                  "explicit steps are consistent with the smaller grid spacing of clustered points.\n")
    text = "\n".join(md)
    return text


"""Why unfiltered SBDF4 grew grid-scale modes on fig12, and why it no longer does.

The curvature3d kappa1-kappa2-omega-L rates (kernel/src/geometry/frame3d.cpp, space::kinematics with
U = kappa1, V = -kappa2, lambda3 = 0) are re-implemented here in numpy and checked against a step
of the runner's own SBDF2 to rounding. Their Jacobian J about the actual fig12 state (an
unfiltered SBDF2 run of share/configs/fig12.toml, through the strand Python module) is taken
by complex step, split into the kernel's stiff part A (read from the model: -q^2 on kappa1,
kappa2, q = 2 pi k / L) and the explicit part E = J - A, and each multistep scheme's
amplification (block companion) matrix is formed; its spectral radius rho is compared with
exp(dt max Re eig J), the semi-discrete system's own growth per step.

The cause: kinematics forms kappa_ss as d_s(d_s kappa) with odd derivatives that drop the Nyquist
mode k = N/2, so J has no -q^2 there; the stiff symbol used to apply -q_N^2 to it all the same,
which left +q_N^2 in E -- an explicit/implicit ratio of exactly -1 at the grid scale, for which
that mode's SBDF-s recurrence reads a(zeta) + X (zeta - 1)^s = 0 (X = dt q_N^2): a root of
modulus up to 1.11 for SBDF4, none above 1 for SBDF2, SBDF3 or CNAB2. The model's
symbol is now 0 at Nyquist; the script shows both splits (the old one built here).

    PYTHONPATH=build/python /usr/bin/python3 share/repro/fig12_stability.py [--quick]
"""
import argparse
import os
import sys
import time

import numpy as np

import strand
from common import REPO

CONFIG = os.path.join(REPO, "share", "configs", "fig12.toml")
SCHEMES = {s["name"]: tuple(np.array(s[x]) for x in "abc") for s in strand.schemes() if s["kind"] == "multistep"}
NAMES = ("sbdf2", "sbdf3", "sbdf4", "cnab2")


def simulation(n, dt, scheme, kind="none"):
    """fig12 at N = n, without the filter unless kind says."""
    return strand.Simulation("curvature3d", CONFIG,
                             {"filter.kind": kind, "time.scheme": scheme, "grid.N": n, "time.dt": dt})


def vector(sim):
    """(kappa1, kappa2, omega, L) of the simulation's state."""
    f = sim.fields
    return np.concatenate([f["kappa1"], f["kappa2"], f["omega"], [sim.scalars["L"]]])


def multiplier(f, symbol, n):
    """A real Fourier multiplier (rfft symbol) on the last axis; applied to the real and imaginary
    parts separately, so that a complex step through it is exact."""
    def real(x):
        return np.fft.irfft(symbol * np.fft.rfft(x, axis=-1), n, axis=-1)
    return real(f.real) + 1j * real(f.imag) if np.iscomplexobj(f) else real(f)


def rates(y, n):
    """The kappa-omega rates of curvature3d for states y (..., 3n + 1), as space::kinematics: the
    grid derivative (Nyquist dropped), W = s_alpha * antiderivative(g) with W(0) = 0, eq. (56);
    lambda1, lambda2 of eq. (50); the kappa1, kappa2, omega rates and L_t = -L <g>."""
    period = 2 * np.pi
    k = np.arange(n // 2 + 1, dtype=float)
    d_alpha = 1j * k
    d_alpha[-1] = 0.0
    anti = np.zeros(n // 2 + 1, dtype=complex)
    anti[1:-1] = 1 / (1j * k[1:-1])
    k1, k2, w, length = y[..., :n], y[..., n:2 * n], y[..., 2 * n:3 * n], y[..., 3 * n]
    s_alpha = (length / period)[..., None]

    def d_s(f):
        return multiplier(f, d_alpha, n) / s_alpha

    g = k1 * k1 + k2 * k2  # U kappa1 - V kappa2
    a = multiplier(g, anti, n)
    tangential = s_alpha * (a - a[..., :1])
    length_t = -length * g.mean(axis=-1)
    rate = (length_t / length)[..., None]
    lambda1 = d_s(k2) - k1 * w + tangential * k2
    lambda2 = d_s(k1) + k2 * w + tangential * k1
    k1_t = d_s(lambda2) + w * lambda1 - k1 * rate
    k2_t = d_s(lambda1) - w * lambda2 - k2 * rate
    w_t = k2 * lambda2 - k1 * lambda1 - w * rate
    return np.concatenate([k1_t, k2_t, w_t, length_t[..., None]], axis=-1)


def diffusion(n, nyquist):
    """The stiff symbol -(2 pi k)^2 (times 1/L^2) of mode k; with nyquist False, 0 at k = N/2."""
    q2 = -(2 * np.pi * np.arange(n // 2 + 1)) ** 2.0
    if not nyquist:
        q2[-1] = 0.0
    return q2


def stiff(y, n, symbol):
    """A(L) y: symbol / L^2 on kappa1 and kappa2, nothing on omega and L (complex-step safe in L)."""
    inv_l2 = 1 / np.asarray(y[..., 3 * n])[..., None] ** 2
    out = np.zeros_like(y)
    for f in range(2):
        x = y[..., f * n:(f + 1) * n]
        out[..., f * n:(f + 1) * n] = inv_l2 * multiplier(x, symbol, n)
    return out


def kernel_symbol(sim, n):
    """The model's stiff symbol (times L^2), checked to be the same for both kappa blocks."""
    spectra = sim.stiff_spectrum()
    symbols = [np.real(b[:, 0]) * sim.scalars["L"] ** 2 for b in spectra]
    assert len(symbols) == 2 and np.allclose(symbols[0], symbols[1])
    return symbols[0]


def jacobian(fun, y):
    """d fun / d y by complex step (exact to rounding: every operation is real-analytic)."""
    step = 1e-30
    return (fun(y[None, :] + 1j * step * np.eye(y.size)).imag / step).T


def step(levels, dt, scheme, n, symbol):
    """One IMEX multistep step of the nonlinear system, as kernel/src/time/stepper.cpp: explicit
    f = F(u) - A(L_j) u at every level, the scalars first, then the stiff solve with L^{n+1}."""
    a, b, c = SCHEMES[scheme]
    rhs = np.zeros_like(levels[0])
    for j in range(1, len(a)):
        y = levels[j - 1]
        ay = stiff(y, n, symbol)
        rhs += -a[j] * y + dt * b[j] * (rates(y, n) - ay) + dt * c[j] * ay
    out = rhs / a[0]
    new_l2 = out[3 * n] ** 2
    for f in range(2):
        x = rhs[f * n:(f + 1) * n]
        out[f * n:(f + 1) * n] = np.fft.irfft(np.fft.rfft(x) / (a[0] - dt * c[0] * symbol / new_l2), n)
    return out


def amplification(scheme, dt, a_part, e_part):
    """The scheme's recurrence for u' = A u + E u (A implicit) as its amplification (block
    companion) matrix's action on the levels (u^n, ..., u^{n+1-s}), stacked; and its size."""
    a, b, c = SCHEMES[scheme]
    steps, m = len(a) - 1, a_part.shape[0]
    inverse = np.linalg.inv(a[0] * np.eye(m) - dt * c[0] * a_part)

    def apply(levels):
        u = levels.reshape(steps, m)
        rhs = -a[1:] @ u + dt * (e_part @ (b[1:] @ u) + a_part @ (c[1:] @ u))
        return np.concatenate([inverse @ rhs, levels[:-m]])
    return apply, steps * m


def dominant(apply, size, rng, krylov=100, restarts=3):
    """The eigenvalue of largest modulus and its eigenvector, by restarted Arnoldi (agrees with
    numpy's dense eigenvalues to 1e-6 at N = 128, stable and unstable)."""
    v = rng.standard_normal(size)
    for _ in range(restarts):
        basis = np.zeros((size, krylov + 1))
        hess = np.zeros((krylov + 1, krylov))
        basis[:, 0] = v / np.linalg.norm(v)
        for j in range(krylov):
            w = apply(basis[:, j])
            for _ in range(2):  # Gram-Schmidt twice
                h = basis[:, :j + 1].T @ w
                w -= basis[:, :j + 1] @ h
                hess[:j + 1, j] += h
            hess[j + 1, j] = np.linalg.norm(w)
            basis[:, j + 1] = w / hess[j + 1, j]
        lam, y = np.linalg.eig(hess[:krylov, :krylov])
        i = np.argmax(abs(lam))
        x = basis[:, :krylov] @ y[:, i]
        v = x.real + x.imag
    return lam[i], x / np.linalg.norm(x)


def describe(x, n):
    """Where an eigenvector (its newest level) lives: share of |x|^2 per field, share of the
    kappa fields' |x|^2 in the Nyquist mode, and where along the curve its kappa envelope peaks."""
    x = x[:3 * n + 1]
    total = np.vdot(x, x).real
    share = [np.vdot(x[f * n:(f + 1) * n], x[f * n:(f + 1) * n]).real / total for f in range(3)]
    kappa = x[:2 * n].reshape(2, n)
    top = sum(abs(np.fft.fft(row)[n // 2]) ** 2 / n for row in kappa) / max(np.vdot(kappa, kappa).real, 1e-300)
    envelope = np.sqrt((abs(kappa) ** 2).sum(axis=0))
    where, peak = np.argmax(envelope) / n, envelope.max() / np.sqrt((envelope ** 2).mean())
    return (f"kappa1 {share[0]:.2f}, kappa2 {share[1]:.2f}, omega {share[2]:.2f}; Nyquist {top:.2f}; "
            f"peak at a/2pi = {where:.2f}, {peak:.1f} x rms")


def state_at(n, t):
    """The unfiltered SBDF2 fig12 state at time t (clean at N = 256, 512 to t = 1.4)."""
    sim = simulation(n, 5e-4, "sbdf2")
    sim.run(until=t)
    return sim


def check_rates(n, t):
    """The largest difference between the runner's SBDF2 step and this script's, at t."""
    sim = simulation(n, 5e-4, "sbdf2")
    sim.run(until=t - 5e-4)
    older = vector(sim)
    sim.run(until=t)
    newer = vector(sim)
    symbol = kernel_symbol(sim, n)
    sim.run(until=t + 5e-4)
    return np.abs(step([newer, older], 5e-4, "sbdf2", n, symbol) - vector(sim)).max()


def linearised(n, t, runs, rng, dense=False):
    """rho of the amplification matrix about the fig12 state at t, for each (dt, schemes) of runs
    with the kernel's split, and for SBDF4 with the old one (-q^2 at Nyquist), against
    exp(dt max Re eig J); dense: also numpy's dense eigenvalues. Returns (split, dt, scheme, rho, exp(dt max Re eig J), X) per line."""
    sim = state_at(n, t)
    y = vector(sim)
    j_full = jacobian(lambda v: rates(v, n), y)
    growth = np.linalg.eigvals(j_full).real.max()
    q_n = np.pi * n / y[-1]
    print(f"N = {n}, t = {t:g} (L = {y[-1]:.3f}, q_N = {q_n:.1f}): max Re eig J = {growth:.3f}")
    rows = []
    for split, symbol in (("old", diffusion(n, True)), ("kernel", kernel_symbol(sim, n))):
        a_part = jacobian(lambda v: stiff(v, n, symbol), y)
        e_part = j_full - a_part
        for dt, schemes in runs:
            for scheme in schemes if split == "kernel" else ("sbdf4",):
                apply, size = amplification(scheme, dt, a_part, e_part)
                lam, x = dominant(apply, size, rng)
                check = ""
                if dense:
                    matrix = np.array([apply(e) for e in np.eye(size)]).T
                    check = f" [dense eigenvalues: rho = {abs(np.linalg.eigvals(matrix)).max():.5f}]"
                rows.append((split, dt, scheme, abs(lam), np.exp(dt * growth), dt * q_n ** 2))
                print(f"  {split} split, dt = {dt:g} (X = dt q_N^2 = {dt * q_n ** 2:.2f}), {scheme}: rho = {abs(lam):.5f} "
                      f"(exp(dt max Re) {np.exp(dt * growth):.5f}){check}; eigenvector {describe(x, n)}", flush=True)
    return rows


def scalar_nyquist(xs):
    """Largest |zeta| of the Nyquist mode's recurrence, exact rate 0 split as -q^2 implicit and
    +q^2 explicit: sum_j a_j zeta^(s-j) = X sum_j (b_j - c_j) zeta^(s-j), X = dt q^2."""
    print("Nyquist mode alone (rate 0 = -q^2 implicit + q^2 explicit), largest |zeta| against X = dt q_N^2:")
    for scheme in NAMES:
        a, b, c = SCHEMES[scheme]
        row = ", ".join(f"{x:g}: {abs(np.roots(a - x * (b - c))).max():.4f}" for x in xs)
        print(f"  {scheme}: {row}")


def nonlinear(n, dt, t_end):
    """This script's SBDF4 on the nonlinear system with the old split (-q^2 at Nyquist), from the
    runner's first four levels: the time its spectral tail (modes above 3N/8, relative to the
    largest mode) passes 5% (the runner's tail limit; None if never), and the tail's growth rate
    per unit time while it is between 1000 times its floor and 1e-3 (below saturation)."""
    sim = simulation(n, dt, "sbdf4")
    levels = []
    for i in range(1, 5):
        sim.run(until=i * dt)
        levels.insert(0, vector(sim))
    t, samples, symbol = 4 * dt, [], diffusion(n, True)
    while t < t_end - 1e-9:
        levels = [step(levels, dt, "sbdf4", n, symbol)] + levels[:-1]
        t += dt
        spectra = [abs(np.fft.rfft(levels[0][f * n:(f + 1) * n])) for f in range(3)]
        samples.append((t, max(s[3 * n // 8:].max() / s.max() for s in spectra)))
        if not samples[-1][1] < 0.05:
            break
    times, tails = np.array(samples).T
    window = (tails > 1e3 * tails.min()) & (tails < 1e-3)
    slope = np.polyfit(times[window], np.log(tails[window]), 1)[0] if window.sum() > 2 else float("nan")
    return (t if not samples[-1][1] < 0.05 else None), slope


def runner_runs(cases):
    """The runner's SBDF4 (the kernel's split), unfiltered unless said: time reached, spectral
    tail and closure residual."""
    print("the runner's SBDF4 now:")
    for n, dt, kind in cases:
        sim = simulation(n, dt, "sbdf4", kind)
        try:
            sim.run()
            tail = max(abs(np.fft.rfft(f))[3 * n // 8:].max() / abs(np.fft.rfft(f)).max() for f in sim.fields.values())
            closure = sim.diagnostics[-1][sim.diagnostic_names.index("closure")]
            print(f"  N = {n}, dt = {dt:g}, filter {kind}: reaches t = {sim.t:.4g}, spectral tail {tail:.2g}, "
                  f"closure {closure:.4g}")
        except strand.BlowUp as e:
            print(f"  N = {n}, dt = {dt:g}, filter {kind}: blows up at t = {e.t:.4g}")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="N = 128, one state and step: the checks, in a few seconds")
    parser.add_argument("--dense", action="store_true",
                        help="with --quick: also the dense eigenvalues (Arnoldi's check; about a minute)")
    args = parser.parse_args()
    start = time.process_time()
    rng = np.random.default_rng(1)
    failures = []
    diff = check_rates(128 if args.quick else 256, 0.9)
    print(f"this script's SBDF2 step against the runner's at t = 0.9: max difference {diff:.2g}")
    if diff > 1e-13:
        failures.append("the re-implemented rates differ from the runner's")
    scalar_nyquist((1, 2, 3, 10, 30, 100, 1000))
    all_four = (5e-4, NAMES)
    if args.quick:
        cases = [(128, 0.9, [(2e-3, ("sbdf2", "sbdf4"))])]
    else:
        cases = [(256, 0.95, [all_four, (1e-4, ("sbdf4",)), (2e-3, ("sbdf2", "sbdf4"))]), (512, 0.25, [(5e-4, ("sbdf4",))]),
                 (512, 0.85, [(1e-4, ("sbdf4",))]), (512, 0.5, [(2e-3, ("sbdf4",))])]
    for n, t, runs in cases:
        for split, dt, scheme, rho, own, x in linearised(n, t, runs, rng, args.quick and args.dense):
            # per unit time: a scheme's rho is exp(dt lambda) + O(dt^(p+1)), not exactly own
            excess = (np.log(rho) - np.log(own)) / dt
            if split == "kernel" and scheme.startswith("sbdf") and excess > 0.5:
                failures.append(f"{scheme} at N = {n}, dt = {dt:g} grows faster than the semi-discrete system")
            if split == "old" and x >= 3 and excess < 10:
                failures.append(f"the old split leaves sbdf4 at N = {n}, dt = {dt:g} (X = {x:.2g}) stable")
    if not args.quick:
        print("this script's SBDF4 with the old split on the nonlinear system (blow-up: the tail passes 5%):")
        for n, dt, t_end in ((256, 5e-4, 1.4), (512, 5e-4, 1.4), (512, 2e-3, 1.4), (512, 1e-4, 1.4)):
            end, slope = nonlinear(n, dt, t_end)
            result = f"blows up at t = {end:.4g}" if end else "clean"
            print(f"  N = {n}, dt = {dt:g}: {result}; tail growth {slope:.0f} per unit time "
                  f"({np.exp(slope * dt):.4f} per step)", flush=True)
        runner_runs(((256, 5e-4, "none"), (256, 5e-4, "exponential"), (512, 5e-4, "none"), (512, 2e-3, "none"),
                     (512, 1e-4, "none")))
    print(f"CPU time {time.process_time() - start:.0f} s")
    for f in failures:
        print("FAILED:", f)
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

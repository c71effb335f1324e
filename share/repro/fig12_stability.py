"""Why unfiltered SBDF4 grows grid-scale modes on fig12 while SBDF2 and CNAB2 do not.

Frozen-coefficient analysis of the kappa1-kappa2-omega-L system of curvature3d (X_t = kappa N,
U = kappa1, V = -kappa2, lambda3 = 0; the rates of kernel/src/frame3d.cpp, kinematics) about a
helix, kappa1 = k0, kappa2 = 0, omega = w0 (a uniform state, so the linearisation is diagonal in
Fourier modes). Per mode q = 2 pi k / L the 3x3 symbol J_q of the full right-hand side is taken
by finite differences of the nonlinear rates; the kernel's stiff part is A_q = diag(-q^2, -q^2,
0) and the explicit part E_q = J_q - A_q. The IMEX multistep scheme applied to
u' = A u + E u has the block companion amplification matrix of its recurrence; the script prints
its spectral radius over the modes of a grid, for the schemes of the kernel's table.

    /usr/bin/python3 share/repro/fig12_stability.py
"""
import numpy as np

SCHEMES = {  # a_0..a_s, b_0..b_s (explicit), c_0..c_s (implicit); kernel/src/scheme.cpp
    "sbdf2": ([1.5, -2.0, 0.5], [0.0, 2.0, -1.0], [1.0, 0.0, 0.0]),
    "sbdf3": ([11 / 6, -3.0, 1.5, -1 / 3], [0.0, 3.0, -3.0, 1.0], [1.0, 0.0, 0.0, 0.0]),
    "sbdf4": ([25 / 12, -4.0, 3.0, -4 / 3, 0.25], [0.0, 4.0, -6.0, 4.0, -1.0], [1.0, 0.0, 0.0, 0.0, 0.0]),
    "cnab2": ([1.0, -1.0, 0.0], [0.0, 1.5, -0.5], [0.5, 0.5, 0.0]),
}


def rates(k1, k2, w, q):
    """The rates of (kappa1, kappa2, omega) for fields k1 e^{iqs} etc. about the helix (complex
    amplitudes of one mode, first order in the perturbation handled by the caller)."""
    n, length = 512, 2 * np.pi
    s = np.arange(n) * length / n
    wave = np.fft.fftfreq(n, d=length / n) * 2 * np.pi

    def d_s(f):
        return np.fft.ifft(1j * wave * np.fft.fft(f))

    def field(base, amp):
        return base + amp * np.exp(1j * q * s)

    kappa1, kappa2, omega = field(K0, k1), field(0.0, k2), field(W0, w)
    u, v = kappa1, -kappa2
    g = u * kappa1 - v * kappa2
    g_hat = np.fft.fft(g - g.mean())
    g_hat[1:] /= 1j * wave[1:]
    tangential = np.fft.ifft(g_hat)
    rate = -g.mean()
    lambda1 = -d_s(v) - u * omega + tangential * kappa2
    lambda2 = d_s(u) - v * omega + tangential * kappa1
    k1_t = d_s(lambda2) + omega * lambda1 - kappa1 * rate
    k2_t = d_s(lambda1) - omega * lambda2 - kappa2 * rate
    w_t = kappa2 * lambda2 - kappa1 * lambda1 - omega * rate
    return np.array([f[0] for f in (k1_t, k2_t, w_t)]), np.exp(1j * q * s[0])


def symbol(q):
    """J_q: the linearised rates of one Fourier mode (integer q on the 2 pi-periodic helix)."""
    eps = 1e-7
    base, _ = rates(0.0, 0.0, 0.0, q)
    j = np.zeros((3, 3), dtype=complex)
    for c in range(3):
        amp = [0.0, 0.0, 0.0]
        amp[c] = eps
        j[:, c] = (rates(*amp, q)[0] - base) / eps
    return j


def radius(scheme, a_part, e_part, dt):
    """Spectral radius of the amplification matrix of the scheme's recurrence for one mode."""
    a, b, c = (np.array(x) for x in SCHEMES[scheme])
    steps, m = len(a) - 1, a_part.shape[0]
    lhs = a[0] * np.eye(m) - dt * c[0] * a_part
    comp = np.zeros((steps * m, steps * m), dtype=complex)
    for j in range(1, steps + 1):
        rhs = -a[j] * np.eye(m) + dt * b[j] * e_part + dt * c[j] * a_part
        comp[:m, (j - 1) * m:j * m] = np.linalg.solve(lhs, rhs)
    comp[m:, :-m] = np.eye((steps - 1) * m)
    return max(abs(np.linalg.eigvals(comp)))


def worst(scheme, dt, modes):
    """Largest growth per step over the modes, and the mode where it is."""
    best = (0.0, 0)
    for k in modes:
        j = symbol(k)
        a_part = np.diag([-k * k, -k * k, 0.0]).astype(complex)
        best = max(best, (radius(scheme, a_part, j - a_part, dt), k))
    return best


def stiff_ratio(scheme, imaginary):
    """The largest explicit eigenvalue, as a fraction mu of the implicit one, that the scheme
    tolerates in the stiff limit: for dt lambda_I = x -> -infinity and dt lambda_E = mu |x| (i or 1)."""
    x, lo, hi = -1e6, 0.0, 2.0
    a_part = np.array([[x]], dtype=complex)
    for _ in range(50):
        mid = 0.5 * (lo + hi)
        e_part = np.array([[mid * abs(x) * (1j if imaginary else 1.0)]])
        lo, hi = (mid, hi) if radius(scheme, a_part, e_part, 1.0) <= 1.0 + 1e-12 else (lo, mid)
    return lo


def scan(omega, tangential, dt, modes):
    """Largest |amplification| (and its mode) per scheme on the helix, with a tangential
    velocity W added to the kappa rows as the advection W d/ds (explicit)."""
    global W0
    W0 = omega
    out = {}
    for scheme in SCHEMES:
        best = (0.0, 0)
        for k in modes:
            a_part = np.diag([-k * k, -k * k, 0.0]).astype(complex)
            e_part = symbol(k) - a_part + np.diag([1j * tangential * k, 1j * tangential * k, 0.0])
            best = max(best, (radius(scheme, a_part, e_part, dt), k))
        out[scheme] = best
    return out


K0, W0 = 1.0, 4.0
if __name__ == "__main__":
    j = symbol(20)
    a_part = np.diag([-400.0, -400.0, 0.0])
    print(f"helix kappa = {K0}, omega = {W0}, mode k = 20 (L = 2 pi): eigenvalues of the explicit part",
          np.round(np.linalg.eigvals(j - a_part).real, 2), "(real: +- 2 omega q)")
    print("stiff limit: the largest explicit/implicit eigenvalue ratio each scheme tolerates")
    for scheme in SCHEMES:
        print(f"  {scheme}: imaginary (advection W d/ds) {stiff_ratio(scheme, True):.4f}, "
              f"real positive (2 omega q) {stiff_ratio(scheme, False):.4f}")
    modes = range(4, 250, 6)
    for omega, tangential, dt in ((4.0, 0.0, 5e-4), (8.0, 0.0, 2e-3), (4.0, 20.0, 5e-4), (4.0, 20.0, 1e-4)):
        row = ", ".join(f"{s} {r:.4f} (k = {k})" for s, (r, k) in scan(omega, tangential, dt, modes).items())
        print(f"omega = {omega:g}, W = {tangential:g}, dt = {dt:g}: largest |amplification| {row}")

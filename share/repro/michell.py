"""The linear theory of a twisted elastic ring (Michell's instability), with the kirchhoff
plugin's damping: growth rates, and the response of kappa(s) to a small initial twist
perturbation of a ring at rest (share/repro/sec75.py compares both with the plugin's runs;
share/repro/test_michell.py checks them against Michell's threshold and the runner).

Linearised about the ring of radius R = 1 with uniform twist omega0 (kirchhoff-derivation.md
§6: K = e^{i omega0 s}, Z = 0, lambda3 = 0, F_T = 0, Phi = -i omega0 K) in the frame that does not
twist, a + ib = e^{-i omega0 s} K - 1, u + iv = e^{-i omega0 s} Z; w, l, f the perturbations of
omega, lambda3, F_T; each Fourier mode e^{ins} (n >= 2; 0 and 1 are the ring's rigid motions)
of the complex-form equations of kirchhoff-derivation.md §0-§4 obeys, with g = 1/Gamma,

    a_t = (1 - n^2) u                      (K_t, with W_s = Re(conj(K) Z) = u)
    b_t = -n^2 v + l
    w_t = i n (l - v)                      (omega_t = lambda3_s - Im(conj(K) Lambda_p))
    l_t = i n w - eta2 l                   (lambda3_t = omega_s - eta2 lambda3)
    u_t = g n^2 a + i n omega0 b - omega0 w + f - eta1 u
    v_t = g n^2 b - i n omega0 a - i n (1 - g) w - eta1 v
    (n^2 + 1) f = -(2 g n^2 a + i n omega0 b - omega0 w)     (the tension equation)

a is kappa - 1 to first order. A twist perturbation w of the ring at rest comes with
b = (frame angle) = w / (i n): the centreline stays a circle. Other radii by scaling: lengths by
R, times by R^2 (omega0 -> omega0 R, eta -> eta R^2, sigma -> sigma / R^2).
"""
import math

import numpy as np

NMAX = 32  # modes n = 2 .. NMAX - 1: far above the last unstable one at the twists used here


def operator(n, omega0, gamma=1.0, eta1=0.0, eta2=0.0):
    """The 6 x 6 matrix of mode n acting on (a, b, w, l, u, v) (unit ring)."""
    g, i, q = 1.0 / gamma, 1j, n * n + 1.0
    m = np.zeros((6, 6), complex)
    m[0, 4] = 1.0 - n * n
    m[1, 5], m[1, 3] = -n * n, 1.0
    m[2, 3], m[2, 5] = i * n, -i * n
    m[3, 2], m[3, 3] = i * n, -eta2
    f = np.array([-2 * g * n * n, -i * n * omega0, omega0]) / q  # f's coefficients of a, b, w
    m[4, :3] = np.array([g * n * n, i * n * omega0, -omega0]) + f
    m[4, 4] = -eta1
    m[5, :3] = [-i * n * omega0, g * n * n, -i * n * (1.0 - g)]
    m[5, 5] = -eta1
    return m


def _scaled(length, omega0, eta1, eta2):
    r = length / (2.0 * math.pi)
    return r, omega0 * r, eta1 * r * r, eta2 * r * r


def rate(n, omega0, gamma=1.0, eta1=0.0, eta2=0.0, length=2.0 * math.pi):
    """The growth rate of mode n: the largest real part of its eigenvalues."""
    r, w0, e1, e2 = _scaled(length, omega0, eta1, eta2)
    return float(np.linalg.eigvals(operator(n, w0, gamma, e1, e2)).real.max()) / (r * r)


def fastest(omega0, gamma=1.0, eta1=0.0, eta2=0.0, length=2.0 * math.pi):
    """(n, sigma) of the fastest-growing mode."""
    rates = [(rate(n, omega0, gamma, eta1, eta2, length), n) for n in range(2, NMAX)]
    sigma, n = max(rates)
    return n, sigma


def kappa_response(omega, t, gamma=1.0, eta1=0.0, eta2=0.0, length=2.0 * math.pi):
    """The linear response of R kappa(s) - 1 to the initial twist omega(s) (samples at equal
    arclength, the ring at rest): complex amplitudes c[k, n] of e^{ins} at the times t[k] (2 |c| is
    the amplitude of the real mode), n < NMAX."""
    r, w0, e1, e2 = _scaled(length, float(np.mean(omega)), eta1, eta2)
    w = np.fft.fft(np.asarray(omega) - np.mean(omega)) / len(omega) * r  # omega -> omega R
    c = np.zeros((len(t), NMAX), complex)
    for n in range(2, NMAX):
        lam, vec = np.linalg.eig(operator(n, w0, gamma, e1, e2))
        x0 = np.zeros(6, complex)
        x0[2], x0[1] = w[n], w[n] / (1j * n)
        coef = np.linalg.solve(vec, x0)
        c[:, n] = (vec[0] * coef * np.exp(np.outer(np.asarray(t) / (r * r), lam))).sum(axis=1)
    return c


def kappa_max(c, nodes, length=2.0 * math.pi):
    """max over s (nodes points) of kappa = (1 + sum_n 2 Re(c_n e^{ins})) / R at each row of c."""
    s = 2.0 * math.pi * np.arange(nodes) / nodes
    field = 2.0 * np.real(c @ np.exp(1j * np.outer(np.arange(c.shape[1]), s)))
    return (1.0 + field.max(axis=1)) * 2.0 * math.pi / length

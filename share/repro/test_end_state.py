#!/usr/bin/python3
"""The measures sec75.py names the rod's end states by, on curves whose answers are known: the
crossings in projection of a circle (0), a figure eight (1) and a trefoil knot (3), whatever
the plane it lies in; the interwound rule's word for a lobed ring and for two arms wound about
each other (RULE).

    /usr/bin/python3 share/repro/test_end_state.py
"""
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sec75  # noqa: E402


def rotated(x):
    """x turned out of the xy-plane (the crossings must not depend on the plane)."""
    a, b = 0.7, 1.1
    rx = np.array([[1, 0, 0], [0, np.cos(a), -np.sin(a)], [0, np.sin(a), np.cos(a)]])
    rz = np.array([[np.cos(b), -np.sin(b), 0], [np.sin(b), np.cos(b), 0], [0, 0, 1]])
    return x @ (rz @ rx).T


def main():
    s = np.linspace(0, 2 * np.pi, 256, endpoint=False)
    circle = np.column_stack([np.cos(s), np.sin(s), 0 * s])
    eight = np.column_stack([np.sin(s), np.sin(s) * np.cos(s), 0.01 * np.cos(s)])
    trefoil = np.column_stack([np.sin(s) + 2 * np.sin(2 * s), np.cos(s) - 2 * np.cos(2 * s), -np.sin(3 * s)])
    for name, x, want in (("circle", circle, 0), ("figure eight", eight, 1), ("trefoil", trefoil, 3)):
        got = sec75.crossings(rotated(x))
        assert got == want, f"{name}: {got} crossings in projection, want {want}"
    assert sec75.word({"order": 0.2, "lobes": 4}) == "clover", "a lobed ring, not interwound, is the paper's clover"
    assert sec75.word({"order": 0.95, "lobes": 3}) == "plectonemic", "two arms wound about each other"
    assert sec75.word({"order": 0.2, "lobes": 1}) == "neither", "an unlobed ring is neither"
    print("crossings in projection 0, 1, 3 (circle, figure eight, trefoil); the rule's words")


if __name__ == "__main__":
    main()

"""Michell's threshold of the twisted ring (kirchhoff): the parameter sweep of
share/configs/sweeps/michell.toml (`runner sweep` over Gamma and the twist), drawn by
share/plot/plot_michell.py into share/report/sweeps/ (michell.png, michell.md) and stamped by
share/reproduce.py with the rest of the report; quick sweeps Gamma = 1 at two twists only.
"""
import os
import shutil
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO, runner_env  # noqa: E402

DIR, CACHE = "sweeps", "README.md"  # where share/reproduce.py keeps this section
PRODUCTS = ["sweeps/michell.md"]  # stamped by share/reproduce.py with this section's comment
WORK = os.path.join(REPO, "runs", "sec80_michell")  # share/reproduce.py sets it under its --work
CONFIG = os.path.join("share", "configs", "sweeps", "michell.toml")
# The sweep of the config's own comment (the README's command); quick: Gamma = 1 either side of sqrt(3).
VARY = (["model.gamma=0.5,1,2", "model.link=0:6:7"], ["model.gamma=1", "model.link=1,2"])


def section(runner, out_dir, quick):
    sweep = os.path.join(WORK, "michell")
    shutil.rmtree(sweep, ignore_errors=True)  # a sweep resumes into its folder: start afresh
    cmd = [os.path.abspath(runner), "sweep", "-q", "--model", "kirchhoff", "--config", os.path.join(REPO, CONFIG),
           "--output", sweep]
    for vary in VARY[quick]:
        cmd += ["--vary", vary]
    subprocess.run(cmd, env=runner_env(), check=True, capture_output=True)
    plot = subprocess.run([sys.executable, os.path.join(REPO, "share", "plot", "plot_michell.py"), sweep, "--out",
                           out_dir, "--title", "michell"], capture_output=True, text=True, check=True)
    rows = [line for line in plot.stdout.splitlines() if line.startswith("| ") and not line.startswith("| Γ")]
    between = sum(row.rstrip(" |").endswith("yes") for row in rows)
    return f"""## Michell's threshold (`kirchhoff`, a parameter sweep)

The twisted ring of `{CONFIG}` swept over Gamma and the twist Tw = model.link
(`runner sweep --vary {' --vary '.join(VARY[quick])}`), each point's growth rate fitted by
`share/plot/plot_michell.py`: the paper (its §4 rod) prints no threshold; the classical one is
Michell's Tw = sqrt(3)/Gamma. For {between} of the {len(rows)} values of Gamma swept, the threshold lies
between the largest twist found stable and the smallest found unstable: the table is in
[michell.md](michell.md).

![the Michell stability diagram](michell.png)
"""

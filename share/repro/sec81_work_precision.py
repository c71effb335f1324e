"""Work-precision at the report's commit: build/bin/bench_work_precision (the runner's build
folder's bin/, a CMake target of share/bench/) writes share/report/work_precision.csv and
share/plot/plot_work_precision.py draws work_precision.png and writes work_precision.md, which
share/reproduce.py stamps with the rest of the report; quick: fig06 alone, one repetition.
"""
import os
import subprocess
import sys

TITLE = "Work–precision at this commit (`bench_work_precision`)"
PRODUCTS = ["work_precision.md"]  # stamped by share/reproduce.py with this section's comment
# The bench's cases, each run once (three repetitions would triple its ~5 min; the wall times are
# this machine's, shared, so noisy); quick: one case.
ARGS = (["--repeat", "1"], ["--repeat", "1", "fig06"])


def markdown(ctx):
    bench = os.path.join(os.path.dirname(ctx.runner), "bench_work_precision")
    if not os.path.exists(bench):
        raise RuntimeError(f"no {os.path.basename(bench)} beside the runner: cmake --build build --target "
                           "bench_work_precision")
    csv = os.path.join(ctx.report_dir, "work_precision.csv")
    with open(csv, "w") as f:
        subprocess.run([bench, *ARGS[ctx.quick]], stdout=f, check=True, env=dict(os.environ, OMP_NUM_THREADS="1"))
    subprocess.run([sys.executable, os.path.join(ctx.repo, "share", "plot", "plot_work_precision.py"), csv],
                   check=True, capture_output=True)
    with open(os.path.join(ctx.report_dir, "work_precision.md")) as f:
        text = f.read()
    targets = text.partition("## Targets\n")[2].partition("\n## ")[0].strip()
    return f"""Error at t_end against wall time and right-hand-side evaluations of fixed-step SBDF4/SBDF2, the
adaptive ARK pairs and the explicit Cartesian rk4 (`share/bench/bench_work_precision.cpp`, its cases
{' '.join(ARGS[ctx.quick])}: each run once, wall time on this shared machine, one thread). The paper
prints no work–precision comparison. The targets (issue 11), computed by
`share/plot/plot_work_precision.py`; every run is in [work_precision.md](work_precision.md):

{targets}

![work-precision](work_precision.png)
"""

#!/usr/bin/python3
"""Reproduce the paper's Section 7 experiments and write share/report/REPORT.md.

    /usr/bin/python3 share/reproduce.py [--runner build-2d/bin/runner] [--quick] [--only sec71_72]
                                        [--report DIR]   # (default share/report; the test suite's smoke run
                                                         #  writes a scratch folder)
Exits 1 when a selected section failed (its failure is still written into the report).

Interface for section modules (so §7.3, §7.4, ... can be added by their authors):
  * each section is a module share/repro/sec*.py, found and run in sorted file-name order;
  * it defines either
      - TITLE (a string) and markdown(ctx) -> str, the section's Markdown body, with figures
        written to ctx.report_dir and linked by bare file name; or
      - section(runner, out_dir, quick) -> str, a self-contained section (its own "## " title)
        that writes its figures and section.md into out_dir = share/report/<module>/;
  * a section's Markdown is kept in share/report/<module>.md (markdown style) or
    share/report/<module>/section.md (section style), so `--only` re-runs some sections and
    REPORT.md still contains the others, as last generated;
  * ctx is a Context (below): ctx.runner (path of the runner), ctx.repo, ctx.report_dir
    (share/report: write figures there, refer to them by file name), ctx.work_dir (scratch run
    folders, not committed), ctx.quick (bool: smaller/fewer runs), ctx.run(...), ctx.scan(...),
    ctx.plot(...) helpers (see their docstrings), and ctx.log(msg).
  * a section must compute every number it prints from runs it makes (no hand-typed results)
    and print the paper's value beside each of ours.
The driver concatenates the sections under a common header and records the wall time.
"""
import argparse
import importlib.util
import json
import os
import re
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


class Context:
    def __init__(self, runner, quick, work_dir, report_dir):
        self.runner = runner
        self.quick = quick
        self.repo = REPO
        self.report_dir = report_dir
        self.work_dir = work_dir
        os.makedirs(self.report_dir, exist_ok=True)
        os.makedirs(self.work_dir, exist_ok=True)

    def log(self, msg):
        print(msg, flush=True)

    def config(self, name):
        return os.path.join(REPO, "share", "configs", name)

    def run(self, model, config, out, sets=()):
        """runner --model M --config C --output work_dir/out --overwrite [--set ...]; returns (exit code, out dir)."""
        out_dir = os.path.join(self.work_dir, out)
        cmd = [self.runner, "-q", "--model", model, "--config", config, "--output", out_dir, "--overwrite"]
        for s in sets:
            cmd += ["--set", s]
        self.log("  $ " + " ".join(cmd[1:]))
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            self.log("    exit %d: %s" % (r.returncode, r.stderr.strip()[:300]))
        return r.returncode, out_dir

    def scan(self, model, config, name, sets=(), extra=()):
        """runner scan-dt ...; returns the parsed JSON (dt_max etc.) or None on failure."""
        js = os.path.join(self.work_dir, name + ".json")
        cmd = [self.runner, "scan-dt", "-q", "--model", model, "--config", config, "--json", js]
        for s in sets:
            cmd += ["--set", s]
        cmd += list(extra)
        self.log("  $ " + " ".join(cmd[1:]))
        t = time.time()
        r = subprocess.run(cmd, capture_output=True, text=True)
        self.log("    -> %s (%.1f s)" % (r.stdout.strip().splitlines()[-1] if r.stdout.strip() else r.stderr.strip()[:200],
                                       time.time() - t))
        if r.returncode != 0 or not os.path.exists(js):
            return None
        with open(js) as f:
            return json.load(f)

    def plot(self, out_dir, prefix, title, panels=4):
        """share/plot/plot2d.py on an output folder, PNGs into the report directory."""
        cmd = [sys.executable, os.path.join(REPO, "share", "plot", "plot2d.py"), out_dir, "--out", self.report_dir,
               "--prefix", prefix, "--title", title, "--panels", str(panels)]
        subprocess.run(cmd, check=True, capture_output=True)
        return [prefix + "_curves.png", prefix + "_kappa.png", prefix + "_history.png"]


def sections(only):
    d = os.path.join(REPO, "share", "repro")
    names = sorted(f[:-3] for f in os.listdir(d) if f.startswith("sec") and f.endswith(".py"))
    for n in names:
        if only and n not in only:
            continue
        spec = importlib.util.spec_from_file_location(n, os.path.join(d, n + ".py"))
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        if hasattr(mod, "section") or hasattr(mod, "markdown"):  # sec75.py is a script of its own
            yield n, mod


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runner", default=os.environ.get("STRAND_RUNNER", os.path.join(REPO, "build-2d", "bin", "runner")))
    ap.add_argument("--quick", action="store_true", help="fewer and smaller runs (skips the N = 512 Cartesian scans)")
    ap.add_argument("--only", nargs="*", help="section modules to run (default: all)")
    ap.add_argument("--assemble", action="store_true", help="run nothing: rebuild REPORT.md from the kept sections")
    ap.add_argument("--work", default=os.path.join(REPO, "runs", "reproduce"), help="scratch folder for the runs")
    ap.add_argument("--report", default=os.path.join(REPO, "share", "report"),
                    help="where REPORT.md, the sections and their figures go")
    a = ap.parse_args()
    ctx = Context(os.path.abspath(a.runner), a.quick, a.work, os.path.abspath(a.report))
    parts, failed = [], []
    for name, mod in sections(None):
        selected = not a.assemble and (not a.only or name in a.only)
        if hasattr(mod, "section"):
            out_dir = os.path.join(ctx.report_dir, name)
            cache = os.path.join(out_dir, "section.md")
        else:
            cache = os.path.join(ctx.report_dir, name + ".md")
        if selected:
            ctx.log(f"== {name}")
            t = time.time()
            try:
                if hasattr(mod, "section"):
                    os.makedirs(out_dir, exist_ok=True)
                    body = mod.section(ctx.runner, out_dir, ctx.quick)
                else:
                    markdown = mod.markdown(ctx)
                    body = (f"## {getattr(mod, 'TITLE', name)}\n\n*(module `share/repro/{name}.py`, "
                            f"{time.time() - t:.0f} s{', --quick' if ctx.quick else ''})*\n\n{markdown}\n")
                with open(cache, "w") as f:
                    f.write(body)
            except Exception as e:  # one broken section must not lose the others
                body = f"## {name}\n\n**This section failed:** `{type(e).__name__}: {e}`\n"
                ctx.log(f"   section {name} failed: {e!r}")
                failed.append(name)
        elif os.path.exists(cache):
            with open(cache) as f:
                body = f.read()
        else:
            body = f"## {name}\n\n*(not generated yet: run `share/reproduce.py --only {name}`)*\n"
        if hasattr(mod, "section"):  # its figures live in share/report/<name>/
            body = re.sub(r"\]\((?!https?:|/|\.\./)([^)]+\.(?:png|svg|md))\)", rf"]({name}/\1)", body)
        parts.append(body.rstrip() + "\n")
    head = ("# strand: the paper's experiments reproduced\n\n"
            "Generated by `/usr/bin/python3 share/reproduce.py` (do not edit by hand): each section "
            "below was produced by its module in `share/repro/` and says how and when. The paper is "
            "Hou, Klapper & Si, J. Comput. Phys. 1998; \"stable\" is defined in "
            "[share/docs/stability.md](../docs/stability.md).\n\n")
    path = os.path.join(ctx.report_dir, "REPORT.md")
    with open(path, "w") as f:
        f.write(head + "\n".join(parts))
    ctx.log("wrote " + path)
    if failed:
        sys.exit(f"error: section(s) failed: {', '.join(failed)}")


if __name__ == "__main__":
    main()

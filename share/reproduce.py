#!/usr/bin/python3
"""Reproduce the paper's Section 7 experiments and write share/report/REPORT.md.

    /usr/bin/python3 share/reproduce.py [--runner build/bin/runner] [--quick] [--only sec71_72 sec75]
                                        [--assemble] [--report DIR] [--work DIR]

One run regenerates every section with one runner build and stamps REPORT.md once with the
commit it ran at (and whether the working tree outside share/report/ had changes). Exits 1 when
a selected section failed (its failure is still written into the report).
  --only S...   runs the named sections and keeps the others as last generated;
  --assemble    runs nothing and rebuilds REPORT.md from the kept sections.
Each kept section carries the commit it was generated at (a first-line comment); REPORT.md is
stamped with that commit when every section agrees and says which differ otherwise, so redo a
part with --only at the same commit as the rest (share/repro/test_report.py checks the
committed report for that).

Interface for section modules:
  * each section is a module share/repro/sec*.py, found and run in sorted file-name order;
  * it defines either
      - TITLE (a string) and markdown(ctx) -> str, the section's Markdown body, with figures
        written to ctx.report_dir and linked by bare file name (kept in share/report/<module>.md); or
      - section(runner, out_dir, quick) -> str, a self-contained section (its own "## " title)
        that writes its figures into out_dir = share/report/<DIR>/ (DIR a module attribute,
        default the module's name) and is kept there as <CACHE> (default section.md);
  * a module may write further Markdown files of its own (PRODUCTS: their paths relative to
    share/report/, e.g. sweeps/michell.md): the driver stamps each with the section's first-line
    comment, so that everything under share/report/ carries the one commit;
  * ctx is a Context (below): ctx.runner (path of the runner), ctx.repo, ctx.report_dir
    (share/report: write figures there, refer to them by file name), ctx.work_dir (scratch run
    folders, not committed), ctx.quick (bool: smaller/fewer runs), ctx.run(...), ctx.scan(...),
    ctx.plot(...) helpers (see their docstrings), and ctx.log(msg);
  * a section computes every number it prints from runs it makes (no hand-typed results), puts
    the paper's value (or "not printed") beside each of ours and a verdict in every table, and
    states no commit of its own (the driver stamps the report).
"""
import argparse
import importlib.util
import json
import os
import re
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "repro"))
from common import stamp  # noqa: E402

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


def sections():
    d = os.path.join(REPO, "share", "repro")
    for n in sorted(f[:-3] for f in os.listdir(d) if f.startswith("sec") and f.endswith(".py")):
        spec = importlib.util.spec_from_file_location(n, os.path.join(d, n + ".py"))
        mod = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(mod)
        yield n, mod


STAMP = re.compile(r"\A<!-- section (\S+): commit (\S+) \((clean|dirty)\), (full|quick), (\d+) s -->\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--runner", default=os.environ.get("STRAND_RUNNER", os.path.join(REPO, "build", "bin", "runner")))
    ap.add_argument("--quick", action="store_true", help="fewer and smaller runs (for the test suite's smoke run)")
    ap.add_argument("--only", nargs="*", help="section modules to run (default: all)")
    ap.add_argument("--assemble", action="store_true", help="run nothing: rebuild REPORT.md from the kept sections")
    ap.add_argument("--work", default=os.path.join(REPO, "runs", "reproduce"), help="scratch folder for the runs")
    ap.add_argument("--report", default=os.path.join(REPO, "share", "report"),
                    help="where REPORT.md, the sections and their figures go")
    a = ap.parse_args()
    ctx = Context(os.path.abspath(a.runner), a.quick, os.path.abspath(a.work), os.path.abspath(a.report))
    known = [name for name, _ in sections()]
    unknown = sorted(set(a.only or []) - set(known))
    if unknown:
        sys.exit(f"error: --only {' '.join(unknown)}: no such section (sections: {', '.join(known)})")
    commit, dirty = stamp()
    started = time.time()
    parts, failed, stamps = [], [], {}
    for name, mod in sections():
        selected = not a.assemble and (not a.only or name in a.only)
        if hasattr(mod, "section"):
            sub = getattr(mod, "DIR", name)
            out_dir = os.path.join(ctx.report_dir, sub)
            cache = os.path.join(out_dir, getattr(mod, "CACHE", "section.md"))
        else:
            sub = None
            cache = os.path.join(ctx.report_dir, name + ".md")
        if selected:
            ctx.log(f"== {name}")
            t = time.time()
            try:
                if sub:
                    os.makedirs(out_dir, exist_ok=True)
                    if hasattr(mod, "WORK"):  # the module's scratch runs go under --work
                        mod.WORK = os.path.join(ctx.work_dir, name)
                    body = mod.section(ctx.runner, out_dir, ctx.quick)
                else:
                    body = f"## {getattr(mod, 'TITLE', name)}\n\n{mod.markdown(ctx)}\n"
                head, _, rest = body.partition("\n")
                body = (f"{head}\n\n*(module `share/repro/{name}.py`, {time.time() - t:.0f} s"
                        f"{', --quick' if ctx.quick else ''})*\n{rest}")
                line = (f"<!-- section {name}: commit {commit} ({'dirty' if dirty else 'clean'}), "
                        f"{'quick' if ctx.quick else 'full'}, {time.time() - t:.0f} s -->\n")
                with open(cache, "w") as f:
                    f.write(line + body)
                for product in getattr(mod, "PRODUCTS", ()):
                    path = os.path.join(ctx.report_dir, product)
                    with open(path) as f:
                        kept = f.read()
                    with open(path, "w") as f:
                        f.write(line + (kept[STAMP.match(kept).end():] if STAMP.match(kept) else kept))
            except Exception as e:  # one broken section must not lose the others
                body = f"## {name}\n\n**This section failed:** `{type(e).__name__}: {e}`\n"
                ctx.log(f"   section {name} failed: {e!r}")
                failed.append(name)
                line = ""
            m = STAMP.match(line)
        elif os.path.exists(cache):
            with open(cache) as f:
                body = f.read()
            m = STAMP.match(body)
            body = body[m.end():] if m else body
        else:
            body = f"## {name}\n\n*(not generated yet: run `share/reproduce.py --only {name}`)*\n"
            m = None
        stamps[name] = (m.group(2), m.group(3), m.group(4)) if m else ("none", "", "")
        if sub:  # its figures live in share/report/<DIR>/
            body = re.sub(r"\]\((?!https?:|/|\.\./|#)([^)]+\.(?:png|svg|md))\)", rf"]({sub}/\1)", body)
        parts.append(body.rstrip() + "\n")
    kinds = set(stamps.values())
    if len(kinds) == 1 and next(iter(kinds))[0] != "none":
        c, state, mode = next(iter(kinds))
        stamp_line = (f"Generated at commit **{c}** (working tree outside share/report/ {state}; {mode} runs) by "
                      f"`share/reproduce.py`, every section with the runner of one build.")
    else:
        listed = ", ".join(f"{n}: {c} {s} {m}".strip() for n, (c, s, m) in stamps.items())
        stamp_line = (f"**The sections come from different runs** ({listed}): rerun `share/reproduce.py` (or "
                      f"`--only` the odd ones out at the others' commit).")
    head = ("# strand: the paper's experiments reproduced\n\n" + stamp_line + " Do not edit by hand: each "
            "section below is written by its module in `share/repro/`. The paper is Hou, Klapper & Si, J. Comput. "
            "Phys. 143 (1998); every table gives the paper's value (or says it prints none) and a verdict; "
            "\"stable\" is defined in [share/docs/stability.md](../docs/stability.md).\n\n"
            "Sections: " + ", ".join(f"[{n}](#{n})" for n in stamps) + ".\n\n")
    path = os.path.join(ctx.report_dir, "REPORT.md")
    with open(path, "w") as f:
        f.write(head + "\n".join(f'<a id="{n}"></a>\n\n{p}' for n, p in zip(stamps, parts)))
    ctx.log(f"wrote {path} ({time.time() - started:.0f} s)")
    if failed:
        sys.exit(f"error: section(s) failed: {', '.join(failed)}")


if __name__ == "__main__":
    main()

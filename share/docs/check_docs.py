#!/usr/bin/python3
"""Checks the front page (README.md) and the manual (share/docs/*.md): every relative link and
image resolves (a #anchor to a heading of its page), every measured block names a benchmark of
share/bench (share/update_readme.py fills it), and the commands run.

    /usr/bin/python3 share/docs/check_docs.py BUILD_DIR SCRATCH_DIR [--links-only]

The commands are the indented shell lines that start with a strand command (build/bin/runner,
/usr/bin/python3, python3, xvfb-run, sh/bash share/...; a line ending in a backslash goes on)
and the fenced ```python blocks, in page order (README.md, then the manual's pages in the order
of its index, share/docs/README.md), run
from SCRATCH_DIR (emptied), which links the repository's folders and BUILD_DIR as build/, so
`runs/...` lands there and a later command reads what an earlier one wrote. Not run, but their
files checked: `bash share/run.sh` and `bash share/test.sh` (CI runs the second; the demo has
its own test), batch scripts (a block opening with #!), cmake/ctest/srun/mpirun/sbatch and
commands with the placeholder prefix P/, share/reproduce.py and share/repro/*.sh (hours: the
report's own runs); a sweep is listed (`--list`: every point validated, none run), and a
script given a run folder that no earlier command wrote is run with --help. Exit 1 naming the
page and line of every failure.
"""
import glob
import os
import re
import shlex
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DOCS = os.path.join(ROOT, "share", "docs")


def pages():
    """README.md, the manual's index, then its pages in the order the index lists them (a later
    page's commands may read what an earlier one's wrote); a page the index misses is an error."""
    index = os.path.join(DOCS, "README.md")
    listed = [os.path.join(DOCS, p) for p in dict.fromkeys(re.findall(r"\]\(([\w.]+\.md)\)", open(index).read()))]
    for page in sorted(set(glob.glob(os.path.join(DOCS, "*.md"))) - set(listed) - {index}):
        fail(page, 1, "not listed in share/docs/README.md")
    return [os.path.join(ROOT, "README.md"), index] + [p for p in listed if os.path.exists(p)]


COMMAND = re.compile(r"^(build/bin/runner|/usr/bin/python3|python3|PYTHONPATH=\S+ /usr/bin/python3|xvfb-run|"
                     r"sh |bash |cmake |ctest |srun |mpirun |sbatch |STRAND_PLUGIN_PATH=)")
NOT_RUN = re.compile(r"^(bash share/(run|test)\.sh|cmake |ctest |srun |mpirun |sbatch |STRAND_PLUGIN_PATH=\S+ P/)|"
                     r"share/reproduce\.py|share/repro/\S+\.sh|tests/fuzz/run\.sh")
TIMEOUT = 600
failures = []


def fail(page, line, message):
    failures.append(f"{os.path.relpath(page, ROOT)}:{line}: {message}")


def slug(heading):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", heading.strip().lower()).replace(" ", "-")


def prose(text):
    """The text without fenced and indented code (no link is taken from code)."""
    text = re.sub(r"^```.*?^```", lambda m: "\n" * m.group(0).count("\n"), text, flags=re.S | re.M)
    return re.sub(r"(?m)^    .*$", "", text)


def check_links(page, text):
    for number, line in enumerate(prose(text).split("\n"), 1):
        for target in re.findall(r"\]\(([^)\s]+)\)", line):
            if re.match(r"^[a-z]+:", target):
                continue
            path, _, anchor = target.partition("#")
            resolved = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
            if not os.path.exists(resolved):
                fail(page, number, f"link {target}: {os.path.relpath(resolved, ROOT)} does not exist")
            elif anchor:
                headings = re.findall(r"(?m)^#+ (.*)$", prose(open(resolved).read()))
                if anchor not in map(slug, headings):
                    fail(page, number, f"link {target}: no heading '#{anchor}' in {os.path.relpath(resolved, ROOT)}")
    for number, line in enumerate(text.split("\n"), 1):
        for name in re.findall(r"<!-- bench:(\w+) -->", line):
            if not os.path.exists(os.path.join(ROOT, "share", "bench", f"bench_{name}.cpp")):
                fail(page, number, f"measured block {name}: no share/bench/bench_{name}.cpp")


def commands(text):
    """(line, kind, text) of the page's commands: kind "sh", "script" (a #! block) or "python"."""
    lines, out, i = text.split("\n"), [], 0
    while i < len(lines):
        if lines[i].startswith("```python"):
            j = lines.index("```", i + 1)
            out.append((i + 1, "python", "\n".join(lines[i + 1:j])))
            i = j + 1
            continue
        if lines[i].startswith("    ") and (i == 0 or not lines[i - 1].strip()) and lines[i].strip().startswith("#!"):
            j = i
            while j < len(lines) and lines[j].strip():
                j += 1
            out.append((i + 1, "script", "\n".join(l.strip() for l in lines[i:j])))
            i = j
            continue
        stripped = lines[i].strip()
        if lines[i].startswith("    ") and COMMAND.match(stripped):
            start, command = i + 1, stripped
            while command.endswith("\\"):
                i += 1
                command = command[:-1].rstrip() + " " + lines[i].strip()
            out.append((start, "sh", command))
        i += 1
    return out


def files_of(command):
    """The repository files a command names (share/..., tests/..., plugins/...)."""
    return [w for w in re.findall(r"(?:share|tests|plugins)/[\w./-]+\.\w+", command)]


def run(page, line, command, scratch, env, shell=True):
    try:
        done = subprocess.run(command if shell else [sys.executable, "-c", command], shell=shell, cwd=scratch,
                              env=env, capture_output=True, text=True, timeout=TIMEOUT)
    except subprocess.TimeoutExpired:
        fail(page, line, f"`{command[:80]}` ran longer than {TIMEOUT} s")
        return
    print(f"{os.path.relpath(page, ROOT)}:{line}: exit {done.returncode}: {command.splitlines()[0][:100]}")
    if done.returncode != 0:
        fail(page, line, f"`{command[:200]}` exited {done.returncode}: {(done.stderr or done.stdout).strip()[-600:]}")


def check_commands(page, text, scratch, env):
    for line, kind, command in commands(text):
        missing = [f for f in files_of(command) if not os.path.exists(os.path.join(ROOT, f))]
        if missing:
            fail(page, line, f"`{command[:80]}` names {', '.join(missing)}, which does not exist")
            continue
        if kind == "python":
            run(page, line, command, scratch, env, shell=False)
        elif kind == "script" or NOT_RUN.search(command):
            continue
        elif command.startswith("xvfb-run") and not (shutil.which("xvfb-run") and shutil.which("pvbatch")):
            continue
        elif re.match(r"^build/bin/runner sweep\b", command):
            run(page, line, command + " --list", scratch, env)
        else:
            words = shlex.split(command.split("#")[0])
            unwritten = [w for w in words if w.startswith("runs/") and not os.path.exists(os.path.join(scratch, w))]
            script = next((w for w in words if w.endswith(".py")), None)
            if script and unwritten and "--output" not in words:
                run(page, line, f"{sys.executable} {script} --help", scratch, env)
            else:
                run(page, line, command, scratch, env)


def main():
    build, scratch = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    texts = {page: open(page).read() for page in pages()}
    for page, text in texts.items():
        check_links(page, text)
    if "--links-only" not in sys.argv:
        shutil.rmtree(scratch, ignore_errors=True)
        os.makedirs(scratch)
        for entry in ("share", "tests", "plugins", "kernel", "runner"):
            os.symlink(os.path.join(ROOT, entry), os.path.join(scratch, entry))
        os.symlink(build, os.path.join(scratch, "build"))
        # python3 is Debian's (the pages' python3 is the one share/setup.sh installs for).
        env = dict(os.environ, PYTHONPATH=os.path.join(build, "python"), MPLBACKEND="Agg", OMP_NUM_THREADS="1",
                   PYTHONDONTWRITEBYTECODE="1", PATH=os.pathsep.join(["/usr/bin", os.environ.get("PATH", "")]))
        for page, text in texts.items():
            check_commands(page, text, scratch, env)
    for f in failures:
        print(f"error: {f}", file=sys.stderr)
    print(f"{len(texts)} pages: {len(failures)} failures")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Fills the measured blocks of README.md and the manual's pages (share/docs/*.md) from
committed benchmarks, so no number is typed by hand.

    /usr/bin/python3 share/update_readme.py [build-dir] [--only NAME ...]

Every block `<!-- bench:NAME -->` ... `<!-- /bench:NAME -->` in those files (or only the named
ones) is replaced by the output of `<build-dir>/bin/bench_NAME`, with the machine and date it
was measured on. A file without blocks is left untouched.
"""
import datetime
import glob
import os
import platform
import re
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
args = sys.argv[1:]
only = set(args[args.index("--only") + 1:]) if "--only" in args else None
args = args[:args.index("--only")] if "--only" in args else args
build = args[0] if args else os.path.join(root, "build")
pages = [os.path.join(root, "README.md")] + sorted(glob.glob(os.path.join(root, "share", "docs", "*.md")))


def fill(match):
    name = match.group(1)
    if only is not None and name not in only:
        return match.group(0)
    exe = os.path.join(build, "bin", "bench_" + name)
    out = subprocess.run([exe], check=True, capture_output=True, text=True).stdout.rstrip()
    cpu = platform.processor() or platform.machine()
    stamp = f"measured {datetime.date.today()} on {os.cpu_count()} cores ({cpu}), `{os.path.relpath(exe, root)}`"
    return f"<!-- bench:{name} -->\n```\n{out}\n```\n{stamp}\n<!-- /bench:{name} -->"


for path in pages:
    text = open(path).read()
    filled = re.sub(r"<!-- bench:(\w+) -->.*?<!-- /bench:\1 -->", fill, text, flags=re.S)
    if filled != text:
        open(path, "w").write(filled)

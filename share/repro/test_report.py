#!/usr/bin/python3
"""Checks the committed reproduction report (share/report/REPORT.md, or the folder given):

  * one commit stamp, of a full run from a clean tree, and every other Markdown file under the
    report folder (the kept sections, the per-model READMEs, work_precision.md, sweeps/*.md)
    opening with the first-line comment share/reproduce.py writes, of that same commit;
  * work_precision.md linked from REPORT.md, and every config of share/configs/variants/ named
    in it (each a row beside the run it varies);
  * no absolute machine path (/usr/..., /work/..., /tmp/..., /home/...) in any generated
    Markdown file or in any shipped config (share/configs/);
  * no statement the code contradicts: the claim that runs are not bit-reproducible because
    of FFTW's measured plans (the kernel's plans are fixed, not timed; runs repeat to the bit);
  * every section module of share/repro/ present and none failed;
  * every table with a column for the paper's value and a verdict column.

    /usr/bin/python3 share/repro/test_report.py [REPORT_DIR]
"""
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from common import REPO  # noqa: E402

# An absolute path of this machine, not one a reader's checkout has (a URL's path does not count).
MACHINE_PATH = re.compile(r"(?<![\w.:/])/(?:usr|work|tmp|home|root|opt|var)/")
STALE = [r"not bit-reproducible", r"measured plans", r"FFTW_MEASURE"]
COMMIT = re.compile(r"\b(?:HEAD|commit) \**([0-9a-f]{7,40})\b")
SECTION = re.compile(r"\A<!-- section (\S+): commit (\S+) \((clean|dirty)\), (full|quick), (\d+) s -->")


def problems(report_dir):
    out = []
    with open(os.path.join(report_dir, "REPORT.md")) as f:
        text = f.read()
    for pat in STALE:
        for m in re.finditer(pat, text):
            out.append(f"REPORT.md:{text.count(chr(10), 0, m.start()) + 1}: stale claim '{m.group(0)}'")
    stamp = re.search(r"^Generated at commit \*\*([0-9a-f]{7,40})\*\* \(working tree outside share/report/ "
                      r"(clean|dirty); (full|quick) runs\)", text, re.M)
    if not stamp:
        out.append("REPORT.md: no single commit stamp (the sections come from different runs, or none)")
    else:
        if stamp.group(2) != "clean" or stamp.group(3) != "full":
            out.append(f"REPORT.md: stamped from a {stamp.group(2)} tree with {stamp.group(3)} runs")
        others = [m.group(1) for m in COMMIT.finditer(text)]
        if others != [stamp.group(1)]:
            out.append(f"REPORT.md: commit stamps {others}, want only {stamp.group(1)}")
    modules = sorted(f[:-3] for f in os.listdir(os.path.join(REPO, "share", "repro"))
                     if f.startswith("sec") and f.endswith(".py"))
    for name in modules:
        if f'<a id="{name}"></a>' not in text:
            out.append(f"REPORT.md: section {name} missing")
    for bad in ("This section failed", "not generated yet"):
        if bad in text:
            out.append(f"REPORT.md: '{bad}'")
    if "](work_precision.md)" not in text:
        out.append("REPORT.md: no link to work_precision.md")
    for variant in sorted(os.listdir(os.path.join(REPO, "share", "configs", "variants"))):
        if f"share/configs/variants/{variant}" not in text:
            out.append(f"REPORT.md: the variant share/configs/variants/{variant} is in no table")
    generated = [os.path.join(root, fn) for root, _, files in os.walk(report_dir) for fn in files if fn.endswith(".md")]
    configs = [os.path.join(root, fn) for root, _, files in os.walk(os.path.join(REPO, "share", "configs"))
               for fn in files if fn.endswith(".toml")]
    for path in sorted(generated + configs):
        with open(path) as f:
            content = f.read()
        name = os.path.relpath(path, report_dir if path in generated else REPO)
        for m in MACHINE_PATH.finditer(content):
            out.append(f"{name}:{content.count(chr(10), 0, m.start()) + 1}: absolute machine path '{m.group(0)}...'")
        if path not in generated or os.path.basename(path) == "REPORT.md":
            continue
        m = SECTION.match(content)
        if not m:
            out.append(f"{name}: no stamp (not written by share/reproduce.py)")
        elif stamp and (m.group(2), m.group(3), m.group(4)) != (stamp.group(1), stamp.group(2), stamp.group(3)):
            out.append(f"{name}: generated at {m.group(2)} ({m.group(3)}, {m.group(4)}), the report at "
                       f"{stamp.group(1)} ({stamp.group(2)}, {stamp.group(3)})")
    lines = text.split("\n")
    for i, line in enumerate(lines[:-1]):
        if line.startswith("|") and re.match(r"^\|(\s*:?-+:?\s*\|)+\s*$", lines[i + 1]):
            head = line.lower()
            if "paper" not in head or "verdict" not in head:
                out.append(f"REPORT.md:{i + 1}: table without a paper and a verdict column: {line[:100]}")
    return out


def main():
    report_dir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(REPO, "share", "report")
    found = problems(report_dir)
    for p in found:
        print(p)
    if found:
        sys.exit(1)
    print("share/report: one commit stamp on every Markdown file, no stale claim, no machine path, every section, "
          "every table with the paper and a verdict")


if __name__ == "__main__":
    main()

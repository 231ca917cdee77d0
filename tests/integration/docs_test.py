#!/usr/bin/python3
"""The docs' commands, run (issue 26): every fenced ```sh block of README.md and docs/*.md.

Each block runs as it is written, under `bash` with `set -euo pipefail`. The blocks of one
page run in order in one folder (a page is one session: a later block may use what an earlier
one made): a fresh folder per page under --work (a new or empty folder) that looks like the
top of a clone to it: `build/bin` (this build's apps and benches), `models/`, `datasets/`,
`scripts/`, `fuzz/` and `tests/` are links to the real ones, `build/bin` is first on PATH (the
README says to put it there), and everything a block writes lands in its folder. Nothing is
written into the source tree (docs/ is not linked, so a command that writes into docs/img
fails). A block that leaves a process running (5 s after its end) fails, and its processes
are killed; a block is stopped after --timeout seconds.

A block is not run when a line of it reads `# not run in the docs test: REASON` (hardware,
FIRASim, a display, over a minute, ...): from that line to the end of the block, so a block
that starts with it is not run at all. The few blocks whose sizes would take over a minute run
with smaller sizes, substituted below in SIZES (each substitution is printed); the docs'
figures are from the full sizes, with the command that made them. Files that other work owns
are covered through OVERRIDES. Synopses (`soty-play match [--model M] ...`) are not commands:
they go in ```text blocks.

A page's pictures: a block that draws the pictures of docs/img writes them into its folder's
img/ (then copied by hand); each must be byte for byte the docs/img file of the same name.

A block (untagged or ```text) whose first line is `$ COMMAND` is a transcript: COMMAND runs
the same way and its standard output must be the rest of the block, line for line.

Usage: docs_test.py --source DIR --bin DIR --work DIR [--only FILE[:LINE]] [--list]
Exits 1 when a block fails, 2 on bad use.
"""
import argparse
import difflib
import glob
import os
import re
import shutil
import signal
import subprocess
import sys
import time

MARK = "# not run in the docs test:"

# (file, a regex on the block's text) -> (pattern, replacement): the docs test's sizes where
# the doc's own would take over a minute. Every one must match (a stale one fails).
SIZES = [
    ("README.md", r"scripts/experiment\.sh", r"bash scripts/experiment\.sh(?= )",
     "bash scripts/experiment.sh build/bin 2"),  # 3 x 200 five-minute games: 2 each
    ("README.md", r"intervention_lab", r"--games \d+", "--games 2"),  # 400-1200 games
    ("README.md", r"--team-size 3 --games 200", r"--games 200", "--games 2"),
    ("docs/asm.md", r"intervention_lab", r"--games 100", "--games 2"),
    ("docs/host.md", r"--self-referee --minutes 1", r"--minutes 1\b", "--minutes 0.2"),  # real time
    ("docs/training.md", r"--games 10", r"--minutes 5", "--minutes 0.5"),
    ("docs/paper-preset.md", r"--preset paper1997", r"--games \d+", "--games 2"),  # 50 and 200
    ("docs/rules-and-robots.md", r"--team-size 3 --games 50", r"--games 50", "--games 2"),
]

# Files the docs' owner cannot edit here: (file, a line of the block) -> reason; the block is
# not run from that line on (the line itself included).
OVERRIDES = [
    ("docs/vision.md", "# A real camera", "needs a camera and a display (soty-record calibrate)"),
]
# Whole files not run: a lab notebook's commands are its record, each with its figures.
NOT_RUN_FILES = {"docs/edge.md": "a lab notebook (its commands are the record of its runs)"}

LINKS = ["models", "datasets", "scripts", "fuzz", "tests"]


def blocks(source):
    """(file, line of the opening fence, info, [lines]) for every fenced block."""
    files = ["README.md"] + sorted(os.path.relpath(p, source)
                                   for p in glob.glob(os.path.join(source, "docs", "*.md")))
    for f in files:
        with open(os.path.join(source, f), encoding="utf-8") as h:
            lines = h.read().split("\n")
        i = 0
        while i < len(lines):
            m = re.match(r"^```\s*(\S*)", lines[i])
            if not m:
                i += 1
                continue
            j = i + 1
            while j < len(lines) and not lines[j].startswith("```"):
                j += 1
            yield f, i + 1, m.group(1), lines[i + 1:j]
            i = j + 1


COMMAND = re.compile(r"^    (bash |build/bin/|soty-|cmake |git |/usr/bin/python3 |h5dump |ctest )")


def indented_commands(source):
    """(file, line) of indented code blocks that start with a command: they belong in ```sh."""
    for f in ["README.md"] + sorted(os.path.relpath(p, source)
                                    for p in glob.glob(os.path.join(source, "docs", "*.md"))):
        if f in NOT_RUN_FILES:
            continue
        with open(os.path.join(source, f), encoding="utf-8") as h:
            lines = h.read().split("\n")
        fenced = False
        for k, line in enumerate(lines):
            if line.startswith("```"):
                fenced = not fenced
            elif not fenced and k > 0 and not lines[k - 1].strip() and COMMAND.match(line):
                yield f, k + 1


def plan(f, body):
    """(the lines to run, the reason the rest is not run or None)."""
    if f in NOT_RUN_FILES:
        return [], NOT_RUN_FILES[f]
    for k, line in enumerate(body):
        if line.strip().startswith(MARK):
            reason = line.strip()[len(MARK):].strip()
            if not reason:
                raise ValueError("%s: '%s' without a reason" % (f, MARK))
            return body[:k], reason
        for of, text, reason in OVERRIDES:
            if of == f and line.strip().startswith(text):
                return body[:k], reason
    return body, None


def substitute(f, text, used):
    for k, (sf, when, pattern, repl) in enumerate(SIZES):
        if sf == f and re.search(when, text):
            new = re.sub(pattern, repl, text)
            if new != text:
                used.add(k)
                print("    size: %s -> %s" % (pattern, repl))
                text = new
    return text


def leftovers(pgid, grace=5.0):
    end = time.monotonic() + grace
    while True:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return False
        if time.monotonic() >= end:
            return True
        time.sleep(0.1)


def run(source, bin_dir, work, f, line, text, timeout):
    page = f.replace("/", "_").replace(".md", "")
    name = "%s-%d" % (page, line)
    d = os.path.join(work, page)
    if not os.path.isdir(d):
        os.makedirs(os.path.join(d, "build"))
        os.symlink(bin_dir, os.path.join(d, "build", "bin"))
        for link in LINKS:
            os.symlink(os.path.join(source, link), os.path.join(d, link))
    script = os.path.join(work, name + ".sh")
    with open(script, "w") as h:
        h.write("set -euo pipefail\n" + text + "\n")
    env = dict(os.environ)
    env["PATH"] = os.path.join(d, "build", "bin") + os.pathsep + env.get("PATH", "")
    # `git show COMMIT:FILE` as from the top of the clone.
    git = subprocess.run(["git", "-C", source, "rev-parse", "--absolute-git-dir"],
                         capture_output=True, text=True)
    if git.returncode == 0:
        env["GIT_DIR"] = git.stdout.strip()
    log = os.path.join(work, name + ".log")
    start = time.monotonic()
    with open(log, "w") as out:
        p = subprocess.Popen(["bash", script], cwd=d, env=env, stdout=out, stderr=subprocess.STDOUT,
                             start_new_session=True)
        try:
            code = p.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            code = "timeout after %g s" % timeout
    left = leftovers(p.pid)
    if left:
        os.killpg(p.pid, signal.SIGKILL)
    seconds = time.monotonic() - start
    problem = None
    if code != 0:
        problem = "exit %s" % code
    elif left:
        problem = "left processes running after its end"
    return problem, seconds, log


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--source", required=True)
    a.add_argument("--bin", required=True)
    a.add_argument("--work", required=True)
    a.add_argument("--only", help="FILE or FILE:LINE (the opening fence's line)")
    a.add_argument("--list", action="store_true", help="list the blocks and what is run")
    a.add_argument("--timeout", type=float, default=240.0, help="seconds a block may take")
    o = a.parse_args()
    source, bin_dir = os.path.abspath(o.source), os.path.abspath(o.bin)
    if not os.path.isfile(os.path.join(bin_dir, "soty-play")):
        print("docs_test: %s/soty-play not found (build first)" % bin_dir, file=sys.stderr)
        return 2
    if os.path.exists(o.work) and (not os.path.isdir(o.work) or os.listdir(o.work)):
        print("docs_test: --work %s must be a new or empty folder" % o.work, file=sys.stderr)
        return 2
    os.makedirs(o.work, exist_ok=True)
    work = os.path.abspath(o.work)
    failures, ran, skipped, used = [], 0, [], set()
    # The README says where the apps are.
    with open(os.path.join(source, "README.md"), encoding="utf-8") as h:
        readme = h.read()
    if not re.search(r"PATH=.*build/bin", readme):
        failures.append("README.md: does not say how to put build/bin on PATH")
    for f, line in indented_commands(source):
        failures.append("%s:%d: an indented command: put it in a ```sh block" % (f, line))
    total = time.monotonic()
    for f, line, info, body in blocks(source):
        if info in ("", "text") and body and body[0].startswith("$ ") and f not in NOT_RUN_FILES:
            if o.list or (o.only and o.only not in (f, "%s:%d" % (f, line))):
                continue
            where = "%s:%d" % (f, line)
            print("== %s (transcript)" % where, flush=True)
            problem, seconds, log = run(source, bin_dir, work, f, line,
                                        body[0][2:] + " 2>/dev/null", o.timeout)
            ran += 1
            if not problem:
                with open(log, encoding="utf-8", errors="replace") as h:
                    got = h.read().rstrip("\n").split("\n")
                want = [l for l in body[1:]]
                while want and not want[-1].strip():
                    want.pop()
                if got != want:
                    problem = "its output differs from the doc's:\n" + "\n".join(
                        difflib.unified_diff(want, got, "doc", "now", lineterm=""))
            print("   %s in %.1f s" % ("ok" if not problem else "FAILED", seconds), flush=True)
            if problem:
                failures.append("%s: %s" % (where, problem))
            continue
        if info not in ("sh", "bash", "shell"):
            continue
        if o.only and o.only not in (f, "%s:%d" % (f, line)):
            continue
        try:
            lines, reason = plan(f, body)
        except ValueError as e:
            failures.append(str(e))
            continue
        text = "\n".join(lines).strip()
        where = "%s:%d" % (f, line)
        if reason:
            skipped.append("%s: %s%s" % (where, "" if text else "all: ", reason))
        if not text or all(l.strip().startswith("#") or not l.strip() for l in lines):
            continue
        if o.list:
            print("%s: runs %d line(s)%s" % (where, len(lines), " (then: %s)" % reason if reason
                                               else ""))
            continue
        print("== %s" % where, flush=True)
        text = substitute(f, text, used)
        problem, seconds, log = run(source, bin_dir, work, f, line, text, o.timeout)
        ran += 1
        print("   %s in %.1f s (log %s)" % (problem or "ok", seconds, log), flush=True)
        if problem:
            with open(log, encoding="utf-8", errors="replace") as h:
                tail = h.read()[-3000:]
            failures.append("%s: %s\n%s" % (where, problem, tail))
    # The pictures the blocks drew are the docs' own.
    for img in sorted(glob.glob(os.path.join(work, "*", "img", "*"))):
        doc = os.path.join(source, "docs", "img", os.path.basename(img))
        page = os.path.basename(os.path.dirname(os.path.dirname(img)))
        if not os.path.isfile(doc):
            failures.append("%s drew img/%s, which docs/img does not have" %
                            (page, os.path.basename(img)))
            continue
        with open(img, "rb") as a_, open(doc, "rb") as b_:
            same = a_.read() == b_.read()
        print("picture %s/img/%s: %s" % (page, os.path.basename(img),
                                          "the same as docs/img's" if same else "DIFFERS"))
        if not same:
            failures.append("%s: img/%s differs from docs/img/%s (redraw it, or say which "
                            "commit drew it)" % (page, os.path.basename(img),
                                                 os.path.basename(img)))
    if not o.list and not o.only:
        for k, (sf, when, pattern, repl) in enumerate(SIZES):
            if k not in used:
                failures.append("SIZES: %s %r -> %r matched no block (stale)" % (sf, pattern, repl))
    if skipped:
        print("\nnot run:\n  " + "\n  ".join(skipped))
    print("\n%d block(s) run in %.1f s, %d not run (in part or whole), %d failure(s)" %
          (ran, time.monotonic() - total, len(skipped), len(failures)))
    for x in failures:
        print("\nFAILED " + x)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The mutation probe (issue 18): does a fast test fail when a safety or timing rule breaks?

For each mutation of the list (tests/mutations.txt, format below) the probe replaces one exact
text of one file in a scratch copy of the tree (never the working tree), rebuilds incrementally
only the test executables the mutation's CTest regex selects, runs those tests without the
`slow` label, and reports:

  caught    a selected test failed (or timed out): the rule is guarded;
  survived  every selected test passed: nothing fast notices the broken rule;
  stale     the text is not found exactly once in the file, the file is missing, or the regex
            selects no fast test: the mutation no longer says anything about the code;
  broken    the mutant does not build: a mutation must compile to say anything about the tests.

It exits 0 only when every mutation was caught, 1 otherwise, 2 on a usage or set-up error.

The scratch copy (default build/mutation-src) persists between runs: each run first syncs it
with the tree (only files whose content differs are rewritten, so their timestamps move and
ninja rebuilds them), configures it once (its own build/<preset> inside it, with ccache when
installed), builds the selected tests and runs them unmutated (the baseline: a test that fails
without any mutation would make every mutation look caught, so the probe stops there). After
each mutation the original text is written back (a new timestamp, so the next build recompiles
it; ccache makes that a cache hit).

The list is line-oriented: records of `key: value` lines, separated by blank lines; a line
starting with `#` is a comment. The value is everything after the colon and one space, up to
the end of the line (trailing blanks dropped), taken literally: no quoting, no escapes. A text
of several lines continues on `find+:` (or `repl+:`) lines, each adding a newline and its value.

  name: mission.early_arrival_met_at_once
  file: firmware/mission/mission.cpp
  find: if (now_s >= tr - eps) {
  repl: if (now_s >= tr - eps - 1e30f) {
  test: ^test_mission_window\\.
  why: an early arrival waits for the window to open (Tr - eps) before declaring met

name is unique (--only selects by it); file is relative to the tree's root; find is the exact
text to replace and must occur exactly once; repl replaces it (empty: the text is deleted); test
is the CTest regex (ctest -R) of the fast tests that must catch it; why (optional) is the rule.
"""
from __future__ import annotations

import argparse
import os
import re
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

KEYS = ("name", "file", "find", "repl", "test", "why")
REQUIRED = ("name", "file", "find", "repl", "test")


class ListError(Exception):
    pass


@dataclass
class Mutation:
    line: int
    name: str = ""
    file: str = ""
    find: str = ""
    repl: str = ""
    test: str = ""
    why: str = ""
    keys: set = field(default_factory=set)  # the keys given, to find missing ones
    # Filled in by the probe.
    verdict: str = ""
    detail: str = ""
    tests: list = field(default_factory=list)
    targets: list | None = None
    seconds: float = 0.0


def parse_list(path: Path) -> list[Mutation]:
    """Reads the mutation list; a malformed record is a ListError naming the file and line."""
    try:
        lines = path.read_text(encoding="utf-8").splitlines()
    except OSError as e:
        raise ListError(f"{path}: cannot read: {e.strerror}")
    out: list[Mutation] = []
    cur: Mutation | None = None

    def close(m: Mutation | None) -> None:
        if m is None:
            return
        missing = [k for k in REQUIRED if k not in m.keys]
        if missing:
            raise ListError(f"{path}:{m.line}: mutation '{m.name or '?'}' lacks {', '.join(missing)}")
        if not m.find:
            raise ListError(f"{path}:{m.line}: mutation '{m.name}': empty find")
        if m.find == m.repl:
            raise ListError(f"{path}:{m.line}: mutation '{m.name}': repl equals find")
        if m.name in {x.name for x in out}:
            raise ListError(f"{path}:{m.line}: mutation name '{m.name}' used twice")
        if Path(m.file).is_absolute() or ".." in Path(m.file).parts:
            raise ListError(f"{path}:{m.line}: mutation '{m.name}': file must be relative to the root: {m.file}")
        try:
            re.compile(m.test)
        except re.error as e:
            raise ListError(f"{path}:{m.line}: mutation '{m.name}': bad test regex: {e}")
        out.append(m)

    for no, raw in enumerate(lines, 1):
        if raw.startswith("#"):
            continue
        if not raw.strip():
            close(cur)
            cur = None
            continue
        key, sep, value = raw.partition(":")
        if not sep or key not in KEYS + ("find+", "repl+"):
            raise ListError(f"{path}:{no}: expected 'key: value' with a key in {', '.join(KEYS)}: {raw!r}")
        if value.startswith(" "):
            value = value[1:]
        value = value.rstrip()
        if cur is None:
            cur = Mutation(line=no)
        if key.endswith("+"):  # a continuation line of a multi-line find or repl
            base = key[:-1]
            if base not in cur.keys:
                raise ListError(f"{path}:{no}: '{key}' without a '{base}' line before it")
            setattr(cur, base, getattr(cur, base) + "\n" + value)
            continue
        if key in cur.keys:
            raise ListError(f"{path}:{no}: '{key}' given twice in one mutation")
        cur.keys.add(key)
        setattr(cur, key, value)
    close(cur)
    if not out:
        raise ListError(f"{path}: no mutations")
    return out


def occurrences(text: str, find: str) -> int:
    """Occurrences of `find` in `text`, overlapping ones included (an exact, unique match)."""
    n, at = 0, text.find(find)
    while at >= 0:
        n += 1
        at = text.find(find, at + 1)
    return n


def tree_files(root: Path) -> list[str]:
    """The files of the tree: git's tracked and untracked-but-not-ignored files; without git (or
    when git sees none: a copy inside an ignored folder), every file but build/, .git and out/."""
    try:
        r = subprocess.run(["git", "ls-files", "-z", "-co", "--exclude-standard"], cwd=root, capture_output=True,
                           check=True)
        files = [f for f in r.stdout.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):
        files = []
    if not files:
        for d, dirs, names in os.walk(root):
            rel = Path(d).relative_to(root)
            dirs[:] = [x for x in dirs if not (rel == Path(".") and x in ("build", ".git", "out"))]
            files += [str(rel / n) for n in names]
    return sorted(f for f in files if not f.startswith("build/") and (root / f).is_file())


def sync(root: Path, scratch: Path) -> int:
    """Makes scratch a copy of root (its build/ aside); rewrites only files whose content differs."""
    files = tree_files(root)
    keep = set(files)
    changed = 0
    for f in files:
        src, dst = root / f, scratch / f
        data = src.read_bytes()
        if dst.is_file() and dst.read_bytes() == data:
            continue
        dst.parent.mkdir(parents=True, exist_ok=True)
        dst.write_bytes(data)
        shutil.copymode(src, dst)
        changed += 1
    for d, dirs, names in os.walk(scratch, topdown=True):
        rel = Path(d).relative_to(scratch)
        if rel == Path("."):
            dirs[:] = [x for x in dirs if x != "build"]
        for n in names:
            if str(rel / n) not in keep and os.path.normpath(str(rel / n)) not in keep:
                (Path(d) / n).unlink()
                changed += 1
    return changed


class Probe:
    def __init__(self, args: argparse.Namespace):
        self.args = args
        self.root: Path = args.root
        self.scratch: Path = args.scratch
        self.bdir = self.scratch / "build" / args.preset
        self.logs = self.scratch / "build" / "mutation-logs"
        self.env = dict(os.environ)
        if shutil.which("ccache"):
            self.env.setdefault("CMAKE_CXX_COMPILER_LAUNCHER", "ccache")
            self.env.setdefault("CMAKE_C_COMPILER_LAUNCHER", "ccache")
            self.env.setdefault("CCACHE_BASEDIR", str(self.root))
            self.env.setdefault("CCACHE_NOHASHDIR", "1")  # restored files hit the cache of any build dir
        self._phony: set[str] | None = None
        self._listed: dict[str, list[str]] = {}

    def run(self, cmd: list[str], log: Path | None = None, cwd: Path | None = None) -> int:
        with open(log, "w") if log else open(os.devnull, "w") as out:
            return subprocess.run(cmd, cwd=cwd, env=self.env, stdout=out, stderr=subprocess.STDOUT).returncode

    def configure(self) -> None:
        log = self.logs / "configure.log"
        if not (self.bdir / "CMakeCache.txt").exists():
            cmd, cwd = ["cmake", "--preset", self.args.preset], self.scratch
        elif (self.bdir / "build.ninja").exists():
            # Re-runs CMake only when a synced CMake file changed, so the test list is current.
            cmd, cwd = ["ninja", "-C", str(self.bdir), "build.ninja"], None
        else:
            cmd, cwd = ["cmake", str(self.bdir)], None
        if self.run(cmd, log, cwd=cwd) != 0:
            die(f"configure of the scratch copy failed: {log}")

    def fast_tests(self, regex: str) -> list[str]:
        """Names of the tests matching `regex` without the slow label (ctest -N)."""
        if regex not in self._listed:
            r = subprocess.run(["ctest", "--test-dir", str(self.bdir), "-N", "-R", regex, "-LE", "slow"],
                               env=self.env, capture_output=True, text=True)
            self._listed[regex] = re.findall(r"^\s*Test\s+#\d+: (\S+)", r.stdout, re.M)
        return self._listed[regex]

    def phony_targets(self) -> set[str]:
        if self._phony is None:
            self._phony = set()
            if (self.bdir / "build.ninja").exists():
                r = subprocess.run(["ninja", "-C", str(self.bdir), "-t", "targets", "all"], capture_output=True,
                                   text=True)
                self._phony = {ln.split(":")[0] for ln in r.stdout.splitlines() if ln.endswith(": phony")}
        return self._phony

    def targets_for(self, tests: list[str]) -> list[str] | None:
        """The executables a test list needs (a CppUTest entry is <executable>.<group>); None: all."""
        names = sorted({t.split(".")[0] for t in tests})
        phony = self.phony_targets()
        return names if names and all(n in phony for n in names) else None

    def build(self, targets: list[str] | None, log: Path) -> bool:
        cmd = ["cmake", "--build", str(self.bdir), "-j", str(self.args.jobs)]
        if targets is not None:
            cmd += ["--target", *targets]
        return self.run(cmd, log) == 0

    def ctest(self, regex: str, log: Path) -> tuple[int, list[str]]:
        cmd = ["ctest", "--test-dir", str(self.bdir), "-R", regex, "-LE", "slow", "-j", str(self.args.jobs),
               "--timeout", str(self.args.timeout), "--output-on-failure"]  # the log shows the failed check
        rc = self.run(cmd, log)
        tail = log.read_text(errors="replace").rpartition("The following tests FAILED:")[2]
        failed = re.findall(r"^\s*\d+ - (\S+) \(", tail, re.M)
        return rc, failed


def die(msg: str) -> None:
    print(f"mutation-probe: {msg}", file=sys.stderr)
    sys.exit(2)


def check_text(m: Mutation, tree: Path) -> str:
    """'' when the mutation's text occurs exactly once in its file of `tree`, else why not."""
    f = tree / m.file
    if not f.is_file():
        return f"no file {m.file}"
    n = occurrences(f.read_text(encoding="utf-8", errors="surrogateescape"), m.find)
    return "" if n == 1 else f"text found {n} times in {m.file}"


def report(i: int, n: int, m: Mutation) -> None:
    print(f"[{i:{len(str(n))}}/{n}] {m.verdict.upper():8} {m.name:40} {m.seconds:6.1f} s  {m.detail}", flush=True)


def main() -> int:
    here = Path(__file__).resolve().parent
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0], epilog="See the module text for the list format.")
    ap.add_argument("--root", type=Path, default=here.parent, help="the tree to mutate a copy of (default: this repo)")
    ap.add_argument("--mutations", type=Path, help="the list (default: <root>/tests/mutations.txt)")
    ap.add_argument("--scratch", type=Path, help="the scratch copy (default: <root>/build/mutation-src)")
    ap.add_argument("--preset", default="host", help="configure preset of the scratch build (default: host)")
    ap.add_argument("--jobs", type=int, default=2, help="build and ctest parallelism (default: 2)")
    ap.add_argument("--timeout", type=int, default=300, help="seconds per test before it counts as failed")
    ap.add_argument("--only", help="only the mutations whose name matches this regex (re.search)")
    ap.add_argument("--list", action="store_true",
                    help="check the list against the tree (text found exactly once) and print it; build nothing")
    ap.add_argument("--no-baseline", action="store_true", help="skip the unmutated run of the selected tests")
    args = ap.parse_args()
    args.root = args.root.resolve()
    args.mutations = (args.mutations or args.root / "tests" / "mutations.txt").resolve()
    args.scratch = (args.scratch or args.root / "build" / "mutation-src").resolve()
    try:
        muts = parse_list(args.mutations)
    except ListError as e:
        die(str(e))
    if args.only:
        muts = [m for m in muts if re.search(args.only, m.name)]
        if not muts:
            die(f"--only {args.only!r} selects no mutation of {args.mutations}")

    if args.list:
        bad = 0
        for m in muts:
            why = check_text(m, args.root)
            bad += bool(why)
            print(f"{'STALE' if why else 'ok':6} {m.name:40} {m.file:40} {m.test}  {why}")
        print(f"mutation-probe --list: {len(muts)} mutations, {bad} stale")
        return 1 if bad else 0

    t_start = time.monotonic()
    probe = Probe(args)
    probe.logs.mkdir(parents=True, exist_ok=True)
    changed = sync(args.root, args.scratch)
    probe.configure()
    print(f"mutation-probe: {len(muts)} mutations of {args.mutations}; scratch copy {args.scratch} "
          f"({changed} files synced), build {probe.bdir}", flush=True)

    valid: list[Mutation] = []
    for m in muts:
        m.detail = check_text(m, args.scratch)
        if not m.detail:
            m.tests = probe.fast_tests(m.test)
            if not m.tests:
                m.detail = f"regex {m.test!r} selects no fast test"
        if m.detail:
            m.verdict = "stale"
        else:
            m.targets = probe.targets_for(m.tests)
            valid.append(m)

    t_base = time.monotonic()
    if valid and not args.no_baseline:
        needs_all = any(m.targets is None for m in valid)
        targets = None if needs_all else sorted({t for m in valid for t in m.targets})
        log = probe.logs / "baseline.build.log"
        if not probe.build(targets, log):
            die(f"the unmutated scratch copy does not build: {log}")
        regex = "|".join(f"({m.test})" for m in valid)
        log = probe.logs / "baseline.test.log"
        rc, failed = probe.ctest(regex, log)
        if rc != 0:
            die(f"baseline: tests fail without any mutation ({', '.join(failed) or 'see log'}): {log}")
    t_base = time.monotonic() - t_base
    print(f"mutation-probe: baseline built and passed in {t_base:.0f} s", flush=True)

    for i, m in enumerate(muts, 1):
        if m.verdict:
            report(i, len(muts), m)
            continue
        t0 = time.monotonic()
        path = args.scratch / m.file
        original = path.read_bytes()
        text = original.decode("utf-8", errors="surrogateescape")
        stem = re.sub(r"[^A-Za-z0-9_.-]", "_", m.name)
        try:
            path.write_bytes(text.replace(m.find, m.repl, 1).encode("utf-8", errors="surrogateescape"))
            build_log = probe.logs / f"{stem}.build.log"
            if not probe.build(m.targets, build_log):
                m.verdict, m.detail = "broken", f"the mutant does not build: {build_log}"
            else:
                rc, failed = probe.ctest(m.test, probe.logs / f"{stem}.test.log")
                if rc != 0:
                    m.verdict = "caught"
                    m.detail = "by " + (", ".join(failed) if failed else "ctest (see log)")
                else:
                    m.verdict = "survived"
                    m.detail = f"{len(m.tests)} fast tests passed: {m.test}"
        finally:
            path.write_bytes(original)  # a new timestamp: the next build recompiles the original
        m.seconds = time.monotonic() - t0
        report(i, len(muts), m)

    counts = {v: sum(m.verdict == v for m in muts) for v in ("caught", "survived", "stale", "broken")}
    elapsed = time.monotonic() - t_start
    print(f"mutation-probe: {len(muts)} mutations: {counts['caught']} caught, {counts['survived']} survived, "
          f"{counts['stale']} stale, {counts['broken']} broken; {elapsed:.0f} s "
          f"(baseline {t_base:.0f} s); logs in {probe.logs}")
    for v in ("survived", "stale", "broken"):
        names = [m.name for m in muts if m.verdict == v]
        if names:
            print(f"mutation-probe: {v}: {' '.join(names)}")
    return 0 if counts["caught"] == len(muts) else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""tests/docs_commands.py BURROW SRC [--list]: run every burrow command the docs show.

Finds every `burrow ...` command in README.md and docs/*.md: each logical line
(backslash continuations joined) of a fenced code block (no info string, or sh,
bash, shell, console) that calls burrow, and each inline code span that is a
whole command (it starts with `burrow ` and names a scenario file or sets a
key). Each runs as written through bash, in a scratch folder that holds links
to the source's scenarios/, docs/, examples/ and tests/ (outputs land there, not
in the source tree), with `burrow` on PATH being BURROW; the commands of one
page run in the order shown, in one folder, so a page may use what an earlier
command of it wrote. A command passes when it exits 0 (or the code its marker
names) within its time limit.

Forms are not commands: a line with placeholders (an upper-case word such as
SCENARIO.ini, X,Y,Z or DIR, an optional part in [brackets], or `...`) shows a
command's shape and is counted, not run.

Markers, an HTML comment (invisible on the rendered page) on the line just
before a code block, or right after an inline span:

    <!-- docs-commands
    PREFIX: ACTION
    -->

PREFIX is how the command starts after `burrow ` (`validate`, `dem --set`,
`*` for every command of the block); ACTION is one of
    append ARGS     run the command with ARGS added (a shorter run: the
                    docs' command as written would take minutes here)
    exit N          the command is shown failing on purpose: expect exit N
    skip REASON     not run, for REASON (e.g. it needs a cluster's scheduler)
A one-line form `<!-- docs-commands: PREFIX: ACTION -->` works too. A marker
that matches no command fails the test (it went stale).

Prints every command with its result, then the counts: run as written, run
shortened, skipped (with reasons), forms. Exit 1 if any command failed.
"""
import glob
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

SHELL_LANGS = {"", "sh", "bash", "shell", "console"}
TIMEOUT_S = 300
MARK_RE = re.compile(r"<!--\s*docs-commands(?P<body>.*?)-->", re.S)
PLACEHOLDER_RE = re.compile(r"^[A-Z][A-Z0-9_]*(\.[a-z]+)?$")


class Cmd:
    def __init__(self, page, line, text):
        self.page, self.line, self.text = page, line, text
        self.action, self.arg, self.marker = None, "", None

    def where(self):
        return "%s:%d" % (self.page, self.line)


def parse_marker(body, page, line):
    """[(prefix, action, arg, (page, line))] of one marker's text"""
    body = body.strip()
    if body.startswith(":"):
        body = body[1:]
    out = []
    for raw in body.splitlines():
        raw = raw.strip()
        if not raw:
            continue
        m = re.match(r"^(?P<prefix>[^:]+?)\s*:\s*(?P<action>append|exit|skip)\b\s*(?P<arg>.*)$", raw)
        if not m:
            raise SystemExit("%s:%d: docs-commands marker %r: expected PREFIX: append ARGS | "
                             "exit N | skip REASON" % (page, line, raw))
        out.append([m["prefix"].strip(), m["action"], m["arg"].strip(), (page, line), 0])
    return out


def is_form(text):
    """a line that shows a command's shape with placeholders"""
    if "..." in text or "[" in text:
        return True
    try:
        words = shlex.split(text, comments=True)
    except ValueError:
        return True
    for w in words:
        for part in re.split(r"[,/=]", w.split("=", 1)[-1] if w.startswith("--") else w):
            if PLACEHOLDER_RE.match(part):
                return True
    return False


LAUNCHERS = {"burrow", "mpirun", "mpiexec", "srun", "sbatch", "time", "env", "nice", "taskset"}


def calls_burrow(text):
    """a shell line that runs burrow: it starts with burrow (after VAR=value
    words) or with a launcher whose arguments call it"""
    words = text.split()
    while words and re.match(r"^[A-Za-z_][A-Za-z0-9_]*=", words[0]):
        words = words[1:]
    if not words or words[0] not in LAUNCHERS:
        return False
    return re.search(r"(^|[\s\"'])burrow(\s|$)", " ".join(words)) is not None


def strip_comment(text):
    """the command without a trailing `# comment` (a '#' starting a word outside quotes)"""
    quote = None
    for i, ch in enumerate(text):
        if quote:
            if ch == quote:
                quote = None
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or text[i - 1].isspace()):
            return text[:i].rstrip()
    return text.rstrip()


def apply_markers(cmds, marks):
    for c in cmds:
        rest = c.text.split("burrow", 1)[1].strip() if "burrow" in c.text else c.text
        for mk in marks:
            prefix = mk[0]
            if prefix == "*" or rest.startswith(prefix):
                if c.action is None:
                    c.action, c.arg, c.marker = mk[1], mk[2], mk
                    mk[4] += 1


def extract(page_path, rel):
    cmds, stale = [], []
    lines = open(page_path, encoding="utf-8").read().split("\n")
    i, pending = 0, []
    while i < len(lines):
        line = lines[i]
        fence = re.match(r"^\s*(```+|~~~+)\s*(\S*)", line)
        if fence:
            lang = fence.group(2).lower()
            j = i + 1
            block = []
            while j < len(lines) and not re.match(r"^\s*" + re.escape(fence.group(1)), lines[j]):
                block.append((j + 1, lines[j]))
                j += 1
            if lang in SHELL_LANGS:
                bcmds = []
                k = 0
                while k < len(block):
                    lno, text = block[k]
                    while text.rstrip().endswith("\\") and k + 1 < len(block):
                        k += 1
                        text = text.rstrip()[:-1] + " " + block[k][1].strip()
                    text = strip_comment(text.strip())
                    if text.startswith("$ "):
                        text = text[2:]
                    if text and calls_burrow(text):
                        bcmds.append(Cmd(rel, lno, text))
                    k += 1
                apply_markers(bcmds, pending)
                cmds += bcmds
            stale += [mk for mk in pending if mk[4] == 0]
            pending = []
            i = j + 1
            continue
        # a marker for the next block (it may span lines)
        if "<!--" in line and "docs-commands" in line:
            start = i
            text = line
            while "-->" not in text and i + 1 < len(lines):
                i += 1
                text += "\n" + lines[i]
            m = MARK_RE.search(text)
            # an inline marker follows a code span on the same line
            if m and not re.search(r"`\s*$", text[: m.start()]):
                stale += [mk for mk in pending if mk[4] == 0]
                pending = parse_marker(m["body"], rel, start + 1)
                rest = text[m.end():].strip()
                i += 1
                if rest:
                    lines[i - 1] = rest
                    i -= 1
                continue
        # inline spans that are whole commands, with a marker right after them;
        # a span may run on into the paragraph's next lines (those lines
        # keep only the spans that start on them)
        joined, j = line, i
        while joined.count("`") % 2 == 1 and j + 1 < len(lines) and lines[j + 1].strip():
            j += 1
            joined += " " + lines[j].strip()
        if "<!--" in joined and "-->" not in joined[joined.rindex("<!--"):] and j + 1 < len(lines):
            joined += " " + lines[j + 1].strip()
        for m in re.finditer(r"`(burrow [^`]*)`(\s*<!--\s*docs-commands(?P<body>.*?)-->)?", joined):
            if m.start() >= len(line):
                continue
            text = m.group(1)
            if not re.search(r"scenarios/|--set ", text):
                if m["body"]:
                    stale.append([text, "marker on an inline span that is not a command", "", (rel, i + 1), 0])
                continue
            c = Cmd(rel, i + 1, text)
            if m["body"]:
                marks = parse_marker(m["body"], rel, i + 1)
                for mk in marks:
                    if mk[0] == "*":
                        mk[0] = text.split("burrow", 1)[1].strip()
                apply_markers([c], marks)
                stale += [mk for mk in marks if mk[4] == 0]
            cmds.append(c)
        if pending and line.strip():
            stale += [mk for mk in pending if mk[4] == 0]
            pending = []
        i += 1
    return cmds, stale


def main():
    if len(sys.argv) < 3:
        print("usage: docs_commands.py BURROW SRC [--list]", file=sys.stderr)
        return 2
    burrow, src = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    list_only = "--list" in sys.argv[3:]
    pages = [os.path.join(src, "README.md")] + sorted(glob.glob(os.path.join(src, "docs", "*.md")))
    allcmds, stale = [], []
    for p in pages:
        c, s = extract(p, os.path.relpath(p, src))
        allcmds += c
        stale += s
    bad = 0
    for mk in stale:
        print("FAIL %s:%d: docs-commands marker '%s: %s %s' matches no command" %
              (mk[3][0], mk[3][1], mk[0], mk[1], mk[2]))
        bad += 1
    counts = {"as written": 0, "shortened": 0, "skipped": 0, "forms": 0, "expected failure": 0}
    skipped = {}
    with tempfile.TemporaryDirectory(prefix="burrow-docs-") as tmp:
        bindir = os.path.join(tmp, "bin")
        os.makedirs(bindir)
        os.symlink(burrow, os.path.join(bindir, "burrow"))
        env = dict(os.environ, PATH=bindir + os.pathsep + os.environ.get("PATH", ""))
        folders = {}
        for c in allcmds:
            if is_form(c.text):
                counts["forms"] += 1
                print("form %s: %s" % (c.where(), c.text))
                continue
            if c.action == "skip":
                counts["skipped"] += 1
                skipped.setdefault(c.arg, []).append(c)
                print("skip %s: %s (%s)" % (c.where(), c.text, c.arg))
                continue
            run = c.text + (" " + c.arg if c.action == "append" else "")
            want = int(c.arg) if c.action == "exit" else 0
            if list_only:
                print("run  %s: %s" % (c.where(), run))
                continue
            if c.page not in folders:
                d = os.path.join(tmp, re.sub(r"[^A-Za-z0-9]+", "_", c.page))
                os.makedirs(d)
                for sub in ("scenarios", "docs", "examples", "tests"):
                    os.symlink(os.path.join(src, sub), os.path.join(d, sub))
                folders[c.page] = d
            t0 = time.monotonic()
            try:
                p = subprocess.run(["bash", "-c", run], cwd=folders[c.page], env=env,
                                   stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                                   stderr=subprocess.STDOUT, timeout=TIMEOUT_S)
                rc, out = p.returncode, p.stdout.decode("utf-8", "replace")
            except subprocess.TimeoutExpired as e:
                rc, out = None, (e.stdout or b"").decode("utf-8", "replace")
            secs = time.monotonic() - t0
            ok = rc == want
            kind = "expected failure" if c.action == "exit" else \
                "shortened" if c.action == "append" else "as written"
            if ok:
                counts[kind] += 1
            print("%s %s: %s (exit %s, %.1f s)" % ("ok  " if ok else "FAIL", c.where(), run,
                                                   "timeout" if rc is None else rc, secs))
            if not ok:
                bad += 1
                print("  expected exit %d; its output:\n    " % want +
                      "\n    ".join(out.rstrip().split("\n")[-25:]))
    print("docs commands: %d run as written, %d shortened, %d expected failures, %d skipped, "
          "%d forms (placeholders), %d failed" %
          (counts["as written"], counts["shortened"], counts["expected failure"],
           counts["skipped"], counts["forms"], bad))
    for why, cs in skipped.items():
        print("  skipped %d: %s (%s)" % (len(cs), why, ", ".join(sorted({c.where() for c in cs}))))
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

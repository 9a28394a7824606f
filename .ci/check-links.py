#!/usr/bin/env python3
"""Checks the relative links of the project's Markdown files.

Usage: .ci/check-links.py [FILE_OR_DIR ...]   (default: every *.md at the top level and under docs/)

Every link or image [text](target) whose target is not a URL must name a file or directory that
exists (relative to the file holding the link), and a #anchor must name a heading of the target
file (GitHub's slugs: lower case, punctuation dropped, spaces to hyphens, -1, -2 ... for
repeats). Links inside code spans and fenced code blocks are not links. Before checking, the
script checks itself on a small tree with one good and four broken links, so it cannot pass by
finding nothing. Exits 0 when every link resolves, 1 otherwise (one line per broken link:
FILE:LINE: target: what is wrong), 2 on a usage error.
"""
import os
import re
import sys
import tempfile

LINK = re.compile(r"!?\[(?:[^\]\\]|\\.)*\]\(\s*<?([^)\s>]*)>?(?:\s+\"[^\"]*\")?\s*\)")
FENCE = re.compile(r"^\s{0,3}(```|~~~)")
CODE_SPAN = re.compile(r"(`+)(?:.*?[^`])?\1(?!`)")
HEADING = re.compile(r"^\s{0,3}(#{1,6})\s+(.*?)\s*#*\s*$")
URL = re.compile(r"^[a-zA-Z][a-zA-Z0-9+.-]*:")


def outside_fences(text):
    """Yields (line number, line) of the lines outside fenced code blocks."""
    fence = None
    for number, line in enumerate(text.splitlines(), 1):
        m = FENCE.match(line)
        if m:
            if fence is None:
                fence = m.group(1)
            elif m.group(1) == fence:
                fence = None
        elif fence is None:
            yield number, line


def prose_lines(text):
    """Yields (line number, line) outside fenced code blocks, code spans blanked."""
    for number, line in outside_fences(text):
        yield number, CODE_SPAN.sub(lambda s: " " * len(s.group(0)), line)


def slug(heading):
    text = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", heading)  # a link in a heading keeps its text
    text = re.sub(r"<[^>]+>", "", text).strip().lower()
    text = "".join(c for c in text if c.isalnum() or c in " -_")
    return text.replace(" ", "-")


def anchors(path, cache):
    if path not in cache:
        seen, found = {}, set()
        with open(path, encoding="utf-8") as f:
            text = f.read()
        for _, line in outside_fences(text):
            h = HEADING.match(line)
            if h:
                base = slug(h.group(2))
                n = seen.get(base, 0)
                seen[base] = n + 1
                found.add(base if n == 0 else f"{base}-{n}")
        found.update(re.findall(r"<a\s+(?:name|id)=\"([^\"]+)\"", text))
        cache[path] = found
    return cache[path]


def check_file(path, cache):
    """Returns the list of problems of one Markdown file."""
    problems = []
    with open(path, encoding="utf-8") as f:
        text = f.read()
    for number, line in prose_lines(text):
        for m in LINK.finditer(line):
            target = m.group(1)
            if not target or URL.match(target):
                continue
            file_part, _, anchor = target.partition("#")
            dest = os.path.normpath(os.path.join(os.path.dirname(path), file_part)) if file_part else path
            where = f"{path}:{number}: {target}"
            if not os.path.exists(dest):
                problems.append(f"{where}: no such file or directory")
            elif anchor and (not dest.endswith(".md") or os.path.isdir(dest)):
                problems.append(f"{where}: an anchor into a file that is not Markdown")
            elif anchor and anchor not in anchors(dest, cache):
                problems.append(f"{where}: no heading with anchor #{anchor} in {dest}")
    return problems


def markdown_files(args):
    files = []
    for arg in args:
        if os.path.isdir(arg):
            for root, dirs, names in os.walk(arg):
                dirs.sort()
                files += [os.path.join(root, n) for n in sorted(names) if n.endswith(".md")]
        elif os.path.isfile(arg):
            files.append(arg)
        else:
            raise FileNotFoundError(arg)
    return files


def check(args):
    cache, problems = {}, []
    for path in markdown_files(args):
        problems += check_file(path, cache)
    return problems


def self_test():
    """The checker must pass a good tree and find each of four broken links."""
    with tempfile.TemporaryDirectory() as tmp:
        os.mkdir(os.path.join(tmp, "docs"))
        files = {
            "README.md": "# Top\n\nSee [tools](docs/tools.md#the-bench-tool-speed) and [me](#top).\n"
                         "`[not a link](nowhere.md)`\n\n```\n[nor this](nowhere.md)\n```\n",
            "docs/tools.md": "# Tools\n\n## The `bench` tool: speed\n\n## Again\n\n## Again\n\n"
                             "Back [up](../README.md), [twice](#again-1).\n",
            "bad.md": "[a](missing.md) [b](docs/tools.md#nope) [c](#again-2x) [d](docs/tools.md#again-2)\n",
        }
        for name, text in files.items():
            with open(os.path.join(tmp, name), "w", encoding="utf-8") as f:
                f.write(text)
        good = check([os.path.join(tmp, "README.md"), os.path.join(tmp, "docs")])
        bad = check([os.path.join(tmp, "bad.md")])
        if good or len(bad) != 4:
            sys.stderr.write("check-links: self-test failed: good tree gave %r, bad file gave %r\n" % (good, bad))
            return False
    return True


def main(argv):
    if any(a in ("-h", "--help") for a in argv):
        print(__doc__.strip())
        return 0
    if not self_test():
        return 1
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    if argv:
        args = argv
    else:
        os.chdir(root)
        args = sorted(n for n in os.listdir(".") if n.endswith(".md")) + (["docs"] if os.path.isdir("docs") else [])
    try:
        problems = check(args)
    except (FileNotFoundError, UnicodeDecodeError) as e:
        sys.stderr.write(f"check-links: {e}\n")
        return 2
    for p in problems:
        sys.stderr.write(f"check-links: {p}\n")
    if problems:
        sys.stderr.write(f"check-links: {len(problems)} broken link(s)\n")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

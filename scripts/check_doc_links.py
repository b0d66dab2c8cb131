#!/usr/bin/env python3
"""Checks the links of the documentation.

    check_doc_links.py REPO

Every relative Markdown link [text](target) in README.md and docs/**/*.md must
name a file or folder that exists, and a target with #anchor must name a
heading of that page (GitHub's anchors: lower case, punctuation dropped,
spaces as hyphens). Links in fenced code are not links. Prints one line per
broken link and exits 1 if there is any, 0 otherwise.
"""
import os
import re
import sys

LINK = re.compile(r"\[[^\]]*\]\(([^)\s]+)\)")


def anchor(heading):
    h = re.sub(r"[^\w\- ]", "", heading.strip().lower())
    return h.replace(" ", "-")


def lines_outside_code(path):
    fence = False
    with open(path, encoding="utf-8") as f:
        for n, line in enumerate(f, 1):
            if line.startswith("```"):
                fence = not fence
            elif not fence:
                yield n, line.rstrip("\n")


def anchors_of(path, cache={}):
    if path not in cache:
        cache[path] = {anchor(l.lstrip("#")) for _, l in lines_outside_code(path) if re.match(r"^#{1,6} ", l)}
    return cache[path]


def pages(repo):
    yield os.path.join(repo, "README.md")
    for folder, _, files in os.walk(os.path.join(repo, "docs")):
        for f in sorted(files):
            if f.endswith(".md"):
                yield os.path.join(folder, f)


def main(argv):
    if len(argv) != 2:
        print(__doc__.strip(), file=sys.stderr)
        return 2
    broken = 0
    for page in pages(argv[1]):
        for n, line in lines_outside_code(page):
            for m in LINK.finditer(line):
                target = m.group(1)
                if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, mailto: ...
                    continue
                path, _, frag = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
                if not os.path.exists(dest):
                    print(f"{page}:{n}: {target}: no such file")
                    broken += 1
                elif frag and dest.endswith(".md") and frag not in anchors_of(dest):
                    print(f"{page}:{n}: {target}: no heading with that anchor")
                    broken += 1
    print(f"{broken} broken link(s)")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

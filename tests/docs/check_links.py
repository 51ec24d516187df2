#!/usr/bin/env python3
"""Every relative link in the project's Markdown files leads somewhere.

    tests/docs/check_links.py [SOURCE_DIR]

Checks README.md, CHANGELOG.md, CONTRIBUTING.md and docs/**/*.md: a link [text](target) to a
path must name a file or folder of the source tree, and a #fragment must name a heading of the
file it points into (GitHub's rule for heading anchors). Links to other sites are not followed.
Exits 1 listing every broken link as FILE:LINE: target: reason.
"""
import os
import re
import sys

LINK = re.compile(r"(?<!!)\[[^\]]*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)|!\[[^\]]*\]\(([^)\s]+)\)")
HEADING = re.compile(r"^(#{1,6})\s+(.*?)\s*#*\s*$")
FENCE = re.compile(r"^\s*(```|~~~)")


def slug(title):
    """GitHub's anchor of a heading: lower case, punctuation dropped, spaces to hyphens."""
    title = re.sub(r"`([^`]*)`", r"\1", title)
    title = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", title)
    s = "".join(c for c in title.lower() if c.isalnum() or c in " -_")
    return s.replace(" ", "-")


def anchors(path):
    seen, out = {}, set()
    fenced = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if FENCE.match(line):
                fenced = not fenced
                continue
            m = None if fenced else HEADING.match(line)
            if not m:
                continue
            base = slug(m.group(2))
            n = seen.get(base, 0)
            seen[base] = n + 1
            out.add(base if n == 0 else f"{base}-{n}")
    return out


def markdown_files(root):
    files = [os.path.join(root, f) for f in ("README.md", "CHANGELOG.md", "CONTRIBUTING.md")]
    for d, _, names in os.walk(os.path.join(root, "docs")):
        files += [os.path.join(d, n) for n in names if n.endswith(".md")]
    return sorted(f for f in files if os.path.isfile(f))


def main(argv):
    root = os.path.abspath(argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(__file__), "..", ".."))
    broken, checked, cache = [], 0, {}
    for md in markdown_files(root):
        fenced = False
        with open(md, encoding="utf-8") as f:
            for number, line in enumerate(f, 1):
                if FENCE.match(line):
                    fenced = not fenced
                    continue
                if fenced:
                    continue
                for m in LINK.finditer(re.sub(r"`[^`]*`", "", line)):
                    target = m.group(1) or m.group(2)
                    if re.match(r"^[a-z][a-z0-9+.-]*:", target):  # http:, https:, mailto:
                        continue
                    checked += 1
                    path, _, fragment = target.partition("#")
                    dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
                    where = f"{os.path.relpath(md, root)}:{number}: {target}"
                    if not os.path.exists(dest):
                        broken.append(f"{where}: no such file")
                    elif not os.path.realpath(dest).startswith(root + os.sep) and os.path.realpath(dest) != root:
                        broken.append(f"{where}: outside the source tree")
                    elif fragment and dest.endswith(".md"):
                        if dest not in cache:
                            cache[dest] = anchors(dest)
                        if fragment not in cache[dest]:
                            broken.append(f"{where}: no heading with the anchor #{fragment}")
    for b in broken:
        print(b)
    print(f"check_links: {checked} links checked, {len(broken)} broken")
    return 1 if broken else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

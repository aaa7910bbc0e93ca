#!/usr/bin/python3
"""The manual's check (ctest docs.check): SOURCE_DIR's README.md and docs/ as a manual.

- every page under docs/ (*.md) is linked from docs/README.md, directly or through a page linked from it;
- no broken relative link in README.md and docs/: each file a link or an image names exists, and each #anchor into a
  Markdown page is one of its headings (GitHub's anchors: lower case, punctuation dropped, spaces to hyphens, -1, -2
  for repeats); links to other sites are not followed;
- no page names an issue number or "the bar" (the regular expression 'issue [0-9]+|the bar', any case): what changed
  and when is CHANGELOG.md's.
Links and words inside code (fenced blocks, indented blocks, `spans`) are not read.

    docs_check.py SOURCE_DIR              exit 0 if the manual passes, 1 naming each problem
    docs_check.py --self-test SOURCE_DIR  the check fails on copies with a broken link, a broken anchor, a page no
                                          index reaches and an issue number, and passes on the unchanged copy
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

FORBIDDEN = re.compile(r"issue [0-9]+|the bar", re.IGNORECASE)
LINK = re.compile(r"!?\[(?:[^\]\[]|\[[^\]]*\])*\]\(([^)\s]+)(?:\s+\"[^\"]*\")?\)")


def prose(text):
    """The page without its code: fenced blocks, indented blocks and inline spans blanked (line numbers kept)."""
    out, fenced = [], False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            out.append("")
            continue
        if fenced or line.startswith("    ") or line.startswith("\t"):
            out.append("")
            continue
        out.append(re.sub(r"`[^`]*`", "``", line))
    return out


def anchors(text):
    """GitHub's anchors of a page's headings."""
    seen, result = {}, set()
    for line in prose(text):
        m = re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        title = m.group(1)
        title = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", title)  # a link's text
        slug = re.sub(r"[^\w\- ]", "", title.lower().replace("`", "")).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        result.add(slug if n == 0 else "%s-%d" % (slug, n))
    return result


def raw_anchors(text):
    """Headings as written, code spans included (a heading's `code` is part of its anchor)."""
    seen, result = {}, set()
    fenced = False
    for line in text.split("\n"):
        if line.lstrip().startswith("```"):
            fenced = not fenced
            continue
        m = None if fenced else re.match(r"^#{1,6}\s+(.*?)\s*#*\s*$", line)
        if not m:
            continue
        title = re.sub(r"!?\[([^\]]*)\]\([^)]*\)", r"\1", m.group(1))
        slug = re.sub(r"[^\w\- ]", "", title.lower()).replace(" ", "-")
        n = seen.get(slug, 0)
        seen[slug] = n + 1
        result.add(slug if n == 0 else "%s-%d" % (slug, n))
    return result


def check(src):
    problems = []
    docs = os.path.join(src, "docs")
    pages = [os.path.join(src, "README.md")]
    for root, _, files in os.walk(docs):
        pages += [os.path.join(root, f) for f in sorted(files) if f.endswith(".md")]
    texts = {}
    for p in pages:
        with open(p, encoding="utf-8") as f:
            texts[os.path.normpath(p)] = f.read()
    links = {}  # page -> the Markdown pages it links to
    for page, text in texts.items():
        rel = os.path.relpath(page, src)
        links[page] = set()
        for number, line in enumerate(prose(text), 1):
            m = FORBIDDEN.search(line)
            if m:
                problems.append("%s:%d: names '%s' (what changed and when belongs in CHANGELOG.md)" %
                                (rel, number, m.group(0)))
            for target in LINK.findall(line):
                if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.IGNORECASE):  # http:, mailto:, ...
                    continue
                path, _, anchor = target.partition("#")
                dest = os.path.normpath(os.path.join(os.path.dirname(page), path)) if path else page
                if not os.path.exists(dest):
                    problems.append("%s:%d: broken link '%s' (no %s)" % (rel, number, target,
                                                                         os.path.relpath(dest, src)))
                    continue
                if dest.endswith(".md"):
                    links[page].add(dest)
                    if anchor:
                        with open(dest, encoding="utf-8") as f:
                            body = f.read()
                        if anchor not in anchors(body) | raw_anchors(body):
                            problems.append("%s:%d: broken anchor '%s' (no such heading in %s)" %
                                            (rel, number, target, os.path.relpath(dest, src)))
    index = os.path.normpath(os.path.join(docs, "README.md"))
    if index not in texts:
        problems.append("docs/README.md: missing (the manual's index)")
    else:
        reached, todo = {index}, [index]
        while todo:
            for q in links.get(todo.pop(), ()):
                if q not in reached and q in texts:
                    reached.add(q)
                    todo.append(q)
        for page in texts:
            if page.startswith(os.path.normpath(docs) + os.sep) and page not in reached:
                problems.append("%s: not linked from docs/README.md, nor from a page it links to" %
                                os.path.relpath(page, src))
    return problems


def self_test(src):
    """The check must pass on a copy of the manual, and fail on each broken copy."""
    def copy(tmp):
        """README.md, CHANGELOG.md and docs/ copied; everything else the pages may link to, linked."""
        for name in os.listdir(src):
            if name in ("README.md", "CHANGELOG.md"):
                shutil.copy(os.path.join(src, name), tmp)
            elif name == "docs":
                shutil.copytree(os.path.join(src, name), os.path.join(tmp, name))
            elif not name.startswith(".") and not name.startswith("build"):
                os.symlink(os.path.abspath(os.path.join(src, name)), os.path.join(tmp, name))

    def append(path, text):
        with open(path, "a", encoding="utf-8") as f:
            f.write(text)

    cases = [  # (name, how the copy is broken, what the check must say; None: it must pass)
        ("unchanged", lambda t: None, None),
        ("a broken link", lambda t: append(os.path.join(t, "docs/reach.md"), "\nSee [the page](no-such-page.md).\n"),
         "docs/reach.md:%d: broken link 'no-such-page.md'"),
        ("a broken anchor", lambda t: append(os.path.join(t, "README.md"), "\n[a section](docs/reach.md#no-such-heading)\n"),
         "README.md:%d: broken anchor 'docs/reach.md#no-such-heading'"),
        ("a broken image", lambda t: append(os.path.join(t, "docs/howto-scene.md"), "\n![a frame](image/no-such.png)\n"),
         "docs/howto-scene.md:%d: broken link 'image/no-such.png'"),
        ("a page no index reaches", lambda t: append(os.path.join(t, "docs/orphan.md"), "# An orphan\n"),
         "docs/orphan.md: not linked from docs/README.md"),
        ("an issue number", lambda t: append(os.path.join(t, "docs/reach.md"), "\nAs issue 12 found.\n"),
         "docs/reach.md:%d: names 'issue 12'"),
        ("the bar", lambda t: append(os.path.join(t, "docs/howto-robot.md"), "\nThe bar is met.\n"),
         "docs/howto-robot.md:%d: names 'The bar'"),
        ("the same words in code", lambda t: append(os.path.join(t, "docs/reach.md"),
                                                    "\n`issue 12` and\n\n    [x](none.md) the bar\n"), None),
    ]
    failed = False
    for name, mutate, expected in cases:
        with tempfile.TemporaryDirectory() as tmp:
            copy(tmp)
            lines = {}
            for page in ("README.md", "docs/reach.md", "docs/howto-scene.md", "docs/howto-robot.md"):
                with open(os.path.join(tmp, page), encoding="utf-8") as f:
                    lines[page] = f.read().count("\n")
            mutate(tmp)
            run = subprocess.run([sys.executable, os.path.abspath(__file__), tmp], capture_output=True, text=True)
            if expected is None:
                ok = run.returncode == 0
            else:
                page = expected.split(":")[0]
                want = expected % (lines[page] + 2) if "%d" in expected else expected
                ok = run.returncode == 1 and any(l.startswith(want) for l in run.stdout.splitlines())
            last = run.stdout.strip().splitlines()[-1] if run.stdout.strip() else ""
            print("%-26s exit %d, %s: %s" % (name, run.returncode, "as expected" if ok else "NOT as expected", last))
            if not ok:
                print(run.stdout)
            failed = failed or not ok
    return 1 if failed else 0


def main():
    if len(sys.argv) == 3 and sys.argv[1] == "--self-test":
        return self_test(sys.argv[2])
    if len(sys.argv) != 2:
        print(__doc__)
        return 2
    problems = check(sys.argv[1])
    for p in problems:
        print(p)
    if problems:
        print("docs check: %d problems" % len(problems))
        return 1
    print("docs check: README.md and docs/ pass (every page reachable from docs/README.md, every relative link and "
          "anchor found, no issue number nor 'the bar')")
    return 0


if __name__ == "__main__":
    sys.exit(main())

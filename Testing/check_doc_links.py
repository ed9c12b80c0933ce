#!/usr/bin/env python3
"""Checks the repository's documentation: every relative link of every .md file must
name a file or folder that exists and, with #anchor, a heading of the target (GitHub's
slug) or an <a id="..."> in it; and no document or source file may cite the design
notes kept outside the repository. Prints each problem; exits 1 if there is any.

usage: check_doc_links.py ROOT"""
import os
import re
import sys
import unicodedata

# Built from pieces so that this file does not match itself.
OUTSIDE = ['DESIGN' + '.md', '../shared/' + 'DESIGN']
SOURCES = ('.md', '.cpp', '.cxx', '.h', '.cu', '.cuh', '.py', '.sh', '.txt', '.in', '.xml',
           '.json', '.cmake')
LINK = re.compile(r'\]\(([^()\s]*)\)')
ANCHOR_TAG = re.compile(r'<a\s+(?:id|name)="([^"]+)"')
FENCE = re.compile(r'^\s*(```|~~~)')


def tracked_files(root):
    """Files of the checkout: hidden folders, build trees (a CMakeCache.txt) and
    nested checkouts left out."""
    for top, dirs, files in os.walk(root):
        dirs[:] = sorted(d for d in dirs if not d.startswith('.') and
                         not os.path.exists(os.path.join(top, d, 'CMakeCache.txt')) and
                         not os.path.exists(os.path.join(top, d, '.git')))
        for f in sorted(files):
            yield os.path.join(top, f)


def prose_lines(text):
    """The lines outside fenced code blocks."""
    inside = False
    for line in text.split('\n'):
        if FENCE.match(line):
            inside = not inside
            continue
        if not inside:
            yield line


def slug(heading):
    """GitHub's anchor for a heading: lower case, markup and punctuation dropped,
    spaces to hyphens."""
    text = re.sub(r'<[^>]*>', '', heading).strip().lower()
    text = re.sub(r'\[([^\]]*)\]\([^)]*\)', r'\1', text)
    out = []
    for ch in text:
        cat = unicodedata.category(ch)
        if ch in ' -_' or cat[0] in 'LNM':
            out.append('-' if ch == ' ' else ch)
    return ''.join(out)


def anchors(path, cache={}):
    if path not in cache:
        found = set()
        counts = {}
        with open(path, encoding='utf-8') as f:
            text = f.read()
        for line in prose_lines(text):
            m = re.match(r'^#{1,6}\s+(.*?)\s*#*\s*$', line)
            if m:
                s = slug(m.group(1))
                n = counts.get(s, 0)
                counts[s] = n + 1
                found.add(s if n == 0 else '%s-%d' % (s, n))
            found.update(ANCHOR_TAG.findall(line))
        cache[path] = found
    return cache[path]


def check_links(root, md):
    problems = []
    with open(md, encoding='utf-8') as f:
        text = f.read()
    for line in prose_lines(text):
        for target in LINK.findall(re.sub(r'`[^`]*`', '', line)):
            if not target or re.match(r'^[a-z][a-z0-9+.-]*:', target):
                continue  # an absolute URL or mailto:
            path, _, anchor = target.partition('#')
            dest = os.path.normpath(os.path.join(os.path.dirname(md), path)) if path else md
            where = '%s: link %s' % (os.path.relpath(md, root), target)
            if not os.path.abspath(dest).startswith(os.path.abspath(root) + os.sep):
                problems.append(where + ': outside the repository')
            elif not os.path.exists(dest):
                problems.append(where + ': no such file')
            elif anchor:
                if not dest.endswith('.md'):
                    problems.append(where + ': an anchor into a file that is not markdown')
                elif anchor not in anchors(dest):
                    problems.append(where + ': no heading or <a id> "%s" there' % anchor)
    return problems


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    root = os.path.abspath(sys.argv[1])
    problems = []
    documents = 0
    for path in tracked_files(root):
        if path.endswith('.md'):
            documents += 1
            problems += check_links(root, path)
        if path.endswith(SOURCES) or os.path.basename(path) in ('Makefile', 'CMakeLists.txt'):
            try:
                with open(path, encoding='utf-8') as f:
                    text = f.read()
            except UnicodeDecodeError:
                continue
            for bad in OUTSIDE:
                if bad in text:
                    problems.append('%s: cites %s, which is not in the repository' %
                                    (os.path.relpath(path, root), bad))
    for p in problems:
        print(p)
    print('%d documents checked, %d problems' % (documents, len(problems)))
    sys.exit(1 if problems else 0)


if __name__ == '__main__':
    main()

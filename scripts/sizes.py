#!/usr/bin/env python3
"""The largest Rust files and functions of the tree, for before/after tables.

    scripts/sizes.py [--rev REV] [--top N] [--with-tests]

Reads the `.rs` files under `crates/` of the working tree, or of commit REV (through `git show`,
nothing is checked out). A file's size is its line count (`wc -l`). A function's size is the
lines from its `fn` line to its closing brace, both included, found by counting braces outside
strings, character literals and comments; a nested function counts within its parent and on
its own. Without `--with-tests`, files under `tests/`, `benches/` or `examples/` (or named
`tests.rs`) and every line
after a file's first top-level `#[cfg(test)]` are left out of the function table (the file
table counts whole files either way). Prints two Markdown tables.
"""
import argparse
import re
import subprocess
import sys

FN = re.compile(r'^\s*(?:pub(?:\([^)]*\))?\s+)?(?:default\s+)?(?:const\s+)?(?:async\s+)?'
                r'(?:unsafe\s+)?(?:extern\s+"[^"]*"\s+)?fn\s+([A-Za-z_][A-Za-z0-9_]*)')
CHAR = re.compile(r"'(?:\\u\{[0-9a-fA-F]+\}|\\x[0-9a-fA-F]{2}|\\.|[^\\'\n])'")


def git(*args):
    return subprocess.run(['git', *args], check=True, capture_output=True, text=True).stdout


def sources(rev):
    if rev:
        names = git('ls-tree', '-r', '--name-only', rev, '--', 'crates').split('\n')
    else:
        names = git('ls-files', '--cached', '--others', '--exclude-standard', '--', 'crates').split('\n')
    for name in sorted(n for n in names if n.endswith('.rs')):
        text = git('show', f'{rev}:{name}') if rev else open(name, encoding='utf-8').read()
        yield name, text


def code_only(text):
    """`text` with strings, character literals and comments blanked (newlines kept)."""
    out, i, n = [], 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            i = n if j < 0 else j
            continue
        if text.startswith('/*', i):
            depth, j = 1, i + 2
            while j < n and depth:
                if text.startswith('/*', j):
                    depth, j = depth + 1, j + 2
                elif text.startswith('*/', j):
                    depth, j = depth - 1, j + 2
                else:
                    j += 1
            out.append('\n' * text.count('\n', i, j))
            i = j
            continue
        raw = re.match(r'b?r(#*)"', text[i:i + 260]) if c in 'br' and (i == 0 or not (text[i - 1].isalnum() or text[i - 1] == '_')) else None
        if raw:
            end = '"' + raw.group(1)
            j = text.find(end, i + raw.end())
            j = n if j < 0 else j + len(end)
            out.append('\n' * text.count('\n', i, j))
            i = j
            continue
        if c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == '\\' else 1
            out.append('\n' * text.count('\n', i, j + 1))
            i = j + 1
            continue
        if c == "'":
            m = CHAR.match(text, i)
            if m:
                i = m.end()
                continue
        out.append(c)
        i += 1
    return ''.join(out)


def functions(name, text, with_tests):
    lines = code_only(text).split('\n')
    if not with_tests:
        if re.search(r'(^|/)(tests|benches|examples)(/|\.rs$)', name):
            return
        for k, line in enumerate(lines):
            if line.startswith('#[cfg(test)]'):
                lines = lines[:k]
                break
    for k, line in enumerate(lines):
        m = FN.match(line)
        if not m:
            continue
        depth, opened = 0, False
        for j in range(k, len(lines)):
            for ch in lines[j]:
                if ch == '{':
                    depth, opened = depth + 1, True
                elif ch == '}':
                    depth -= 1
                elif ch == ';' and not opened and depth == 0:
                    break  # a declaration without a body
            else:
                if opened and depth == 0:
                    yield j - k + 1, f'{name}:{k + 1}', m.group(1)
                    break
                continue
            break


def main():
    ap = argparse.ArgumentParser(description=__doc__.split('\n')[0])
    ap.add_argument('--rev', help='a commit (default: the working tree)')
    ap.add_argument('--top', type=int, default=12)
    ap.add_argument('--with-tests', action='store_true')
    a = ap.parse_args()
    files, fns = [], []
    for name, text in sources(a.rev):
        files.append((text.count('\n'), name))
        fns.extend(functions(name, text, a.with_tests))
    print(f'| lines | file ({a.rev or "working tree"}) |\n| ---: | --- |')
    for n, name in sorted(files, reverse=True)[:a.top]:
        print(f'| {n} | {name} |')
    print(f'\n| lines | function | at |\n| ---: | --- | --- |')
    for n, at, fn in sorted(fns, key=lambda t: (-t[0], t[1]))[:a.top]:
        print(f'| {n} | `{fn}` | {at} |')
    total = sum(n for n, _ in files)
    print(f'\n{len(files)} files, {total} lines; {len(fns)} functions, '
          f'{sum(1 for f in fns if f[0] > 80)} over 80 lines')


if __name__ == '__main__':
    sys.exit(main())

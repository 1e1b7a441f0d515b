#!/usr/bin/env python3
"""Import cycles between the modules of a crate: `scripts/module_cycles.py [SRC_DIR]`.

Reads every `.rs` file under SRC_DIR (default crates/fusionnav/src), takes the paths it names
with `crate::`, `super::` or `self::` (in `use` items and in code), and reports each cycle of
the graph "module A names an item of module B", at two levels: the crate's top-level modules
(`nav`, `sim`, ...), and the files of one module among themselves (`nav/methods.rs` and
`nav/navigator.rs`). Tests (`#[cfg(test)]` blocks from the attribute on) are left out. Exits 1
when there is a cycle."""
import re
import sys
from pathlib import Path

src = Path(sys.argv[1] if len(sys.argv) > 1 else "crates/fusionnav/src")
PATH = re.compile(r"\b(crate|super|self)((?:::\w+)+)")
USE_GROUP = re.compile(r"\buse\s+(crate|super|self)((?:::\w+)*)::\{([^;]*)\};", re.S)


def module_of(f: Path):
    """The file's module path inside the crate: ['nav', 'navigator'] for nav/navigator.rs."""
    parts = list(f.relative_to(src).with_suffix("").parts)
    if parts[-1] in ("mod", "lib"):
        parts = parts[:-1]
    return parts


def resolve(base, head, rest):
    """An absolute module path for `head::rest` named in module `base`."""
    if head == "crate":
        return rest
    if head == "self":
        return base + rest
    up = base[:-1]
    while rest and rest[0] == "super":
        up, rest = up[:-1], rest[1:]
    return up + rest


def targets(f: Path):
    text = f.read_text()
    cut = text.find("#[cfg(test)]")
    if cut >= 0:
        text = text[:cut]
    text = re.sub(r"//[^\n]*", "", text)
    base = module_of(f)
    names = []
    for m in USE_GROUP.finditer(text):
        prefix = [p for p in m.group(2).split("::") if p]
        for item in re.split(r"[,\s]+", m.group(3)):
            item = item.strip("{} ")
            if item:
                names.append(resolve(base, m.group(1), prefix + item.split("::")))
    for m in PATH.finditer(text):
        names.append(resolve(base, m.group(1), [p for p in m.group(2).split("::") if p]))
    return base, names


files = sorted(src.rglob("*.rs"))
modules = {tuple(module_of(f)) for f in files}
top, inner = {}, {}
for f in files:
    base, names = targets(f)
    for n in names:
        # The longest prefix of `n` that is a module (a file).
        while n and tuple(n) not in modules:
            n = n[:-1]
        if not n or not base:
            continue
        if n[0] != base[0]:
            top.setdefault(base[0], set()).add(n[0])
        elif len(base) > 1 and len(n) > 1 and n[:2] != base[:2]:
            inner.setdefault(tuple(base[:2]), set()).add(tuple(n[:2]))


def cycles(graph):
    found, seen = [], set()
    def walk(node, stack):
        for nxt in sorted(graph.get(node, ()), key=str):
            if nxt in stack:
                cyc = stack[stack.index(nxt):]
                key = frozenset(cyc)
                if key not in seen:
                    seen.add(key)
                    found.append(cyc + [nxt])
            elif len(stack) < 12:
                walk(nxt, stack + [nxt])
    for node in sorted(graph, key=str):
        walk(node, [node])
    return found


bad = 0
for level, graph in (("top-level modules", top), ("files within a module", inner)):
    cs = cycles(graph)
    show = lambda m: m if isinstance(m, str) else "::".join(m)
    print(f"{level}: {sum(len(v) for v in graph.values())} dependencies, {len(cs)} cycle(s)")
    for c in cs:
        print("  " + " -> ".join(show(m) for m in c))
    bad += len(cs)
sys.exit(1 if bad else 0)

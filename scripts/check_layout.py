#!/usr/bin/env python3
"""The layout rules of the workspace, checked: no source file over 500
lines, and modules that import one way.

For every crate under crates/, each `.rs` file of `src/` is a module
(`lib.rs`, `a.rs` or `a/mod.rs`, `a/b.rs`, ...). A file depends on another
when it names an item there: `crate::a::b::item`, `super::b::item`,
`self::c` (the longest module path named decides the file). A parent's
`pub use child::...` re-export is not a dependency: it is how a module
shows its children. Test modules (from `#[cfg(test)]` on) do not count.

Two checks:
- no cycle among the files of a crate;
- no cycle among the sibling modules under any parent, each module taken
  with everything below it (`run/*` against `staging/*`).

Prints every violation and exits with 1 if there is one.
"""

import re
import sys
from pathlib import Path

MAX_LINES = 500
ROOT = Path(__file__).resolve().parent.parent


def module_files(src: Path):
    """Module path (a tuple) -> file, for one crate's src/."""
    mods = {}
    for f in sorted(src.rglob("*.rs")):
        rel = f.relative_to(src).with_suffix("")
        parts = list(rel.parts)
        if parts in (["lib"], ["main"]):
            parts = []
        elif parts[-1] == "mod":
            parts = parts[:-1]
        mods[tuple(parts)] = f
    return mods


def code_of(f: Path) -> list[str]:
    """The file's lines up to its test module, comments dropped."""
    out = []
    for line in f.read_text().splitlines():
        if line.strip().startswith("#[cfg(test)]"):
            break
        line = re.sub(r'"(?:[^"\\]|\\.)*"', '""', line)
        line = line.split("//", 1)[0]
        out.append(line)
    return out


def expand_use(text: str) -> list[str]:
    """`a::{b, c::{d, e}}` -> `a::b`, `a::c::d`, `a::c::e`."""
    text = text.strip().rstrip(";").strip()
    i = text.find("{")
    if i < 0:
        return [text.split(" as ")[0].strip()]
    prefix, body = text[:i], text[i + 1 : text.rfind("}")]
    parts, depth, cur = [], 0, ""
    for ch in body:
        if ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        depth += ch == "{"
        depth -= ch == "}"
        cur += ch
    parts.append(cur)
    out = []
    for p in parts:
        if p.strip():
            out += [prefix + q for q in expand_use(p)]
    return out


def references(module: tuple, is_dir_module: bool, lines: list[str]):
    """(path, is_reexport) for every path a file names inside its crate."""
    # `super` of a.rs and of a/mod.rs is the parent of `a`.
    here = module
    text = "\n".join(lines)
    found = []
    for m in re.finditer(r"(pub(?:\([a-z]+\))?\s+)?use\s+([^;]+);", text):
        for path in expand_use(m.group(2)):
            found.append((path, bool(m.group(1))))
    stripped = re.sub(r"(pub(?:\([a-z]+\))?\s+)?use\s+[^;]+;", "", text)
    for m in re.finditer(r"(?<![\w:])(\$?crate|super|self)((?:::\w+)+)", stripped):
        found.append((m.group(1) + m.group(2), False))
    out = []
    for path, reexport in found:
        segs = [s for s in path.replace(" ", "").split("::") if s]
        if not segs:
            continue
        if segs[0] in ("crate", "$crate"):
            base, rest = [], segs[1:]
        elif segs[0] == "super":
            base, rest = list(here), segs
            while rest and rest[0] == "super":
                base = base[:-1]
                rest = rest[1:]
        elif segs[0] == "self":
            base, rest = list(here), segs[1:]
        else:
            # `use child::x` inside a module names its own child.
            base, rest = list(here), segs
        out.append((tuple(base), rest, reexport))
    return out


def resolve(mods, base, rest):
    """The longest module path base + rest[:k] that is a file."""
    best = None
    for k in range(len(rest) + 1):
        cand = base + tuple(rest[:k])
        if cand in mods:
            best = cand
    return best


def cycles(nodes, edges):
    """Strongly connected components with more than one node (Tarjan)."""
    index, low, stack, on, out = {}, {}, [], set(), []
    counter = [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in edges.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    sys.setrecursionlimit(10000)
    for v in nodes:
        if v not in index:
            visit(v)
    return out


def name(m):
    return "::".join(m) or "crate"


def check_crate(crate: Path):
    problems = []
    src = crate / "src"
    mods = module_files(src)
    edges = {m: set() for m in mods}
    for m, f in mods.items():
        is_dir = f.name in ("mod.rs", "lib.rs", "main.rs")
        for base, rest, reexport in references(m, is_dir, code_of(f)):
            target = resolve(mods, base, rest)
            if target is None or target == m:
                continue
            # A parent re-exporting a child's item shows it; it does not use it.
            if reexport and target[: len(m)] == m:
                continue
            edges[m].add(target)
    for comp in cycles(list(mods), edges):
        problems.append(f"{crate.name}: import cycle among files: {', '.join(name(c) for c in comp)}")
    # Siblings under each parent, each with its whole subtree.
    parents = {m[:-1] for m in mods if m}
    for p in sorted(parents):
        children = sorted({m[len(p)] for m in mods if len(m) > len(p) and m[: len(p)] == p})
        sib = {c: set() for c in children}
        for m, targets in edges.items():
            if len(m) <= len(p) or m[: len(p)] != p:
                continue
            for t in targets:
                if len(t) > len(p) and t[: len(p)] == p and t[len(p)] != m[len(p)]:
                    sib[m[len(p)]].add(t[len(p)])
        for comp in cycles(children, sib):
            where = name(p)
            problems.append(f"{crate.name}: import cycle among the modules of {where}: {', '.join(comp)}")
    return problems


def main():
    problems = []
    for f in sorted((ROOT / "crates").rglob("*.rs")):
        if "target" in f.parts:
            continue
        n = len(f.read_text().splitlines())
        if n > MAX_LINES:
            problems.append(f"{f.relative_to(ROOT)}: {n} lines (at most {MAX_LINES})")
    for crate in sorted((ROOT / "crates").iterdir()):
        if (crate / "src").is_dir():
            problems += check_crate(crate)
    for p in problems:
        print(p)
    if problems:
        sys.exit(1)
    print(f"layout: no file over {MAX_LINES} lines, no import cycle")


if __name__ == "__main__":
    main()

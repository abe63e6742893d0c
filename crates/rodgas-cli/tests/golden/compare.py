#!/usr/bin/env python3
"""Compare two golden folders number by number (before a re-record: the
recorded folder against record.sh's output written elsewhere):
    compare.py OLD NEW
prints, per file and field/column, how many numbers changed and the largest
relative change; keys only in NEW (compatible extensions) are counted, any
other difference (text, shape, missing file) is listed. Checks are matched
by (figure, name) as tests/golden.rs matches them."""
import csv, json, os, sys, math
old, new = sys.argv[1], sys.argv[2]
rows = []
problems = []
def rel(a, b):
    if a == b or (isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b)): return 0.0
    d = abs(a - b); s = max(abs(a), abs(b))
    return d / s if s > 0 else math.inf
def num(x):
    try: return float(x)
    except: return None
def walk(a, b, path, acc):
    if isinstance(a, dict) and isinstance(b, dict):
        for k in a:
            if k == "wall_time_s": continue
            if k not in b: problems.append(f"{path}/{k} missing in new"); continue
            walk(a[k], b[k], f"{path}/{k}", acc)
        for k in b:
            if k not in a and k != "wall_time_s": problems.append(f"{path}/{k} new key")
    elif isinstance(a, list) and isinstance(b, list):
        if len(a) != len(b): problems.append(f"{path} length {len(a)} -> {len(b)}"); return
        for i, (x, y) in enumerate(zip(a, b)): walk(x, y, f"{path}[]" if not isinstance(x,(dict)) else f"{path}[{i}]", acc)
    elif isinstance(a, bool) or isinstance(b, bool) or isinstance(a, str) or isinstance(b, str) or a is None or b is None:
        if a != b: problems.append(f"{path}: {a!r} -> {b!r}")
    else:
        r = rel(float(a), float(b))
        e = acc.setdefault(path, [0, 0, 0.0]); e[0] += 1
        if r > 0: e[1] += 1; e[2] = max(e[2], r)
for d in sorted(os.listdir(old)):
    po, pn = os.path.join(old, d), os.path.join(new, d)
    files = [""] if os.path.isfile(po) else sorted(os.listdir(po))
    for f in files:
        fo, fn = (po, pn) if f == "" else (os.path.join(po, f), os.path.join(pn, f))
        name = d if f == "" else f"{d}/{f}"
        if not os.path.exists(fn): problems.append(f"{name} missing"); continue
        if fo.endswith(".json"):
            acc = {}
            ja, jb = json.load(open(fo)), json.load(open(fn))
            if isinstance(ja, list):  # checks: matched by (figure, name), as tests/golden.rs does
                key = lambda c: f"{c['figure']}/{c['name']}"
                ja = {key(c): {k: v for k, v in c.items() if k != "note"} for c in ja}
                jb = {key(c): c for c in jb}
            walk(ja, jb, "", acc)
            for k, (n, c, m) in acc.items():
                if c: rows.append((name, k, n, c, m))
        elif fo.endswith(".csv"):
            a = list(csv.reader(open(fo))); b = list(csv.reader(open(fn)))
            if len(a) != len(b) or a[:1] != b[:1]: problems.append(f"{name}: shape/header {len(a)} -> {len(b)}"); continue
            acc = {}
            for ra, rb in zip(a[1:], b[1:]):
                for col, x, y in zip(a[0], ra, rb):
                    xa, ya = num(x), num(y)
                    if xa is None or ya is None:
                        if x != y: problems.append(f"{name}/{col}: {x} -> {y}")
                        continue
                    r = rel(xa, ya); e = acc.setdefault(col, [0, 0, 0.0]); e[0] += 1
                    if r > 0: e[1] += 1; e[2] = max(e[2], r)
            for k, (n, c, m) in acc.items():
                if c: rows.append((name, k, n, c, m))
print(f"{'file':40s} {'field/column':70s} {'numbers':>8s} {'changed':>8s} {'max rel':>9s}")
for r in rows: print(f"{r[0]:40s} {r[1][:70]:70s} {r[2]:8d} {r[3]:8d} {r[4]:9.2e}")
print("max relative change overall:", max((r[4] for r in rows), default=0.0))
added = [p for p in problems if p.endswith("new key")]
problems = [p for p in problems if not p.endswith("new key")]
print("keys only in the new outputs (compatible extensions, not compared):", len(added))
print("other differences (non-numeric, shape, missing):", len(problems))
for p in problems[:50]: print("  ", p)

#!/usr/bin/env python3
"""Compares two output trees file by file: identical bytes, or (for JSON, CSV and text) the same
text with every number equal within a relative tolerance. Prints the worst relative difference
per file, so that a refactor that reorders floating-point operations can say how far (in units of
the last place) its outputs moved.
    scripts/compare_numbers.py BEFORE_DIR AFTER_DIR [--rel 1e-12] [--abs 0]
Exit 0 when every file matches within the tolerance, 1 otherwise."""
import argparse, os, re, sys

NUM = re.compile(r'[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?')

def tokens(text):
    parts, nums, pos = [], [], 0
    for m in NUM.finditer(text):
        parts.append(text[pos:m.start()]); nums.append(float(m.group())); pos = m.end()
    parts.append(text[pos:])
    return parts, nums

def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('before'); ap.add_argument('after'); ap.add_argument('--rel', type=float, default=1e-12)
    ap.add_argument('--abs', type=float, default=0.0, help='differences below this pass whatever their relative size (rounding noise of quantities that are zero in exact arithmetic)')
    a = ap.parse_args()
    names = set()
    for root in (a.before, a.after):
        for d, _, fs in os.walk(root):
            names |= {os.path.relpath(os.path.join(d, f), root) for f in fs}
    bad = identical = 0
    for n in sorted(names):
        p, q = os.path.join(a.before, n), os.path.join(a.after, n)
        if not (os.path.exists(p) and os.path.exists(q)):
            print(f'{n}: only in {"after" if os.path.exists(q) else "before"}'); bad += 1; continue
        x, y = open(p, 'rb').read(), open(q, 'rb').read()
        if x == y:
            identical += 1; continue
        (tx, nx), (ty, ny) = tokens(x.decode(errors='replace')), tokens(y.decode(errors='replace'))
        if tx != ty or len(nx) != len(ny):
            print(f'{n}: text differs'); bad += 1; continue
        rel = [abs(u - v) / max(abs(u), abs(v), 1e-300) for u, v in zip(nx, ny) if abs(u - v) > a.abs]
        worst = max(rel, default=0.0)
        ok = worst <= a.rel
        bad += 0 if ok else 1
        print(f'{n}: numbers differ, worst relative {worst:.3g}{"" if ok else "  > tolerance"}')
    print(f'compare_numbers: {identical} identical, {len(names) - identical} differ, {bad} beyond {a.rel:g}')
    return 1 if bad else 0

if __name__ == '__main__':
    sys.exit(main())

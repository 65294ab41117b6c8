#!/usr/bin/env python3
"""massif_flat.py MASSIF_OUT [SNAPSHOT|peak] [--depth K]: the heap of one detailed snapshot
attributed to the innermost pdfe frame (or the innermost named frame below main when none),
summed and sorted. With --chain the two innermost pdfe frames."""
import re, sys
from collections import defaultdict

path = sys.argv[1]
want = sys.argv[2] if len(sys.argv) > 2 else 'peak'
chain = '--chain' in sys.argv
keyre = next((a.split('=',1)[1] for a in sys.argv if a.startswith('--key=')), None)
lines = open(path).read().split('\n')
# snapshots
snaps = []
i = 0
while i < len(lines):
    if lines[i].startswith('snapshot='):
        s = {'n': int(lines[i].split('=')[1])}
        j = i + 1
        while j < len(lines) and not lines[j].startswith('snapshot=') :
            l = lines[j]
            if l.startswith('mem_heap_B='): s['heap'] = int(l.split('=')[1])
            if l.startswith('mem_heap_extra_B='): s['extra'] = int(l.split('=')[1])
            if l.startswith('time='): s['time'] = int(l.split('=')[1])
            if l.startswith('heap_tree='): s['tree'] = l.split('=')[1]; s['start'] = j + 1
            j += 1
        s['end'] = j
        snaps.append(s)
        i = j
    else:
        i += 1
if want == 'peak':
    snap = [s for s in snaps if s.get('tree') == 'peak'][0]
elif want == 'list':
    for s in snaps:
        print(s['n'], s['time'], s['heap'], s.get('tree'))
    sys.exit()
else:
    snap = [s for s in snaps if s['n'] == int(want)][0]
node_re = re.compile(r'^( *)n(\d+): (\d+) (.*)$')
stack = []  # (indent, label)
totals = defaultdict(int)
def simplify(label):
    m = re.match(r'0x[0-9A-F]+: (.*) \(in (.*)\)$', label) or re.match(r'0x[0-9A-F]+: (.*) \((.*)\)$', label)
    f = m.group(1) if m else label
    f = re.sub(r'\(.*', '', f)  # drop argument list
    return f
def is_pdfe(f):
    return f.startswith('pdfe::') and 'Registry' not in f and '_Function_handler' not in f and 'lambda' not in f.split('::')[-1]
for l in lines[snap['start']:snap['end']]:
    m = node_re.match(l)
    if not m: continue
    ind, nch, b, label = len(m.group(1)), int(m.group(2)), int(m.group(3)), m.group(4)
    while stack and stack[-1][0] >= ind: stack.pop()
    stack.append((ind, simplify(label)))
    if nch == 0 and b > 0:
        frames = [f for _, f in stack[1:]]  # from allocation fn outward
        p = [f for f in frames if is_pdfe(f)]
        if 'below massif' in label or 'in ' in label and 'places' in label:
            key = ('(below threshold) under ' + (p[0] if p else frames[-2] if len(frames) > 1 else '?'))
        elif keyre:
            q = [f for f in frames if re.match(keyre, f)]
            key = (q[0] + '  [' + (p[0] if p else '') + ']') if q else (p[0] if p else frames[0])
        elif p:
            key = ' < '.join(p[:2]) if chain else p[0]
        else:
            key = frames[0] if frames else label
        # the non-pdfe frame right below the pdfe one (what it allocates)
        totals[key] += b
tot = sum(totals.values())
print(f"snapshot {snap['n']} time {snap['time']/1e9:.3f} GB-alloc, heap {snap['heap']/2**20:.1f} MiB, extra {snap.get('extra',0)/2**20:.1f} MiB")
for k, v in sorted(totals.items(), key=lambda kv: -kv[1]):
    if v / tot < 0.002: continue
    print(f"{v/2**20:9.2f} MiB {100*v/tot:5.1f} %  {k[:200]}")

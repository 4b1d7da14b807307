#!/usr/bin/env bash
# Holds the modules the build makes (build/modules.txt, written by cmake/modules.cmake) against
# the table of modules in docs/DESIGN.md section 2:
#   check-layering.sh build/modules.txt docs/DESIGN.md
# Fails (exit 1), naming the module, when a module is in one and not the other, when what it may
# use differs, when the modules' uses make a circle, or when a module's tests link a module that
# uses it (a test reaching up past the module it tests) or one the table does not give them, and
# when the drawing of the floors ("floor N  module module ...") puts a module on another floor
# than its uses make it (one above the highest it uses; floor 1 uses nothing).
set -euo pipefail
if [ $# -ne 2 ]; then
  echo "usage: check-layering.sh MODULES_TXT DESIGN_MD" >&2
  exit 2
fi
exec python3 - "$1" "$2" <<'EOF'
import re, sys

modules_txt, design_md = sys.argv[1], sys.argv[2]
built, tests = {}, {}
for line in open(modules_txt):
    head, _, uses = line.rstrip("\n").partition(":")
    words = head.split()
    if words[0] == "tests":
        tests[words[1]] = set(uses.split())
    else:
        built[words[0]] = (words[1], set(uses.split()))

# Rows of the table: | `name` | `folder` | uses | its tests also use | what it holds |
design = {}
for n, line in enumerate(open(design_md), 1):
    m = re.match(r"\|\s*`([a-z_]+)`\s*\|\s*`([a-z_/]+)/?`\s*\|([^|]*)\|([^|]*)\|", line)
    if not m:
        continue
    names = lambda cell: set(re.findall(r"`([a-z_]+)`", cell))
    design[m.group(1)] = (m.group(2).rstrip("/"), names(m.group(3)), names(m.group(4)), n)

bad = []
for name in sorted(set(built) | set(design)):
    if name not in design:
        bad.append(f"module {name} ({built[name][0]}) is built but not in the table of {design_md}")
        continue
    folder, uses, test_uses, line = design[name]
    if name not in built:
        bad.append(f"{design_md}:{line}: module {name} is in the table but not built")
        continue
    if built[name][0] != folder:
        bad.append(f"{design_md}:{line}: {name} is built from {built[name][0]}, the table says {folder}")
    if built[name][1] != uses:
        more, fewer = built[name][1] - uses, uses - built[name][1]
        bad.append(f"{design_md}:{line}: {name} uses " + ", ".join(
            [f"{m} (not in the table)" for m in sorted(more)] +
            [f"not {m} (the table says it does)" for m in sorted(fewer)]))

def closure(name, seen=None):
    seen = set() if seen is None else seen
    for u in built.get(name, ("", set()))[1]:
        if u not in seen:
            seen.add(u)
            closure(u, seen)
    return seen

for name in built:
    if name in closure(name):
        bad.append(f"module {name} uses itself through {sorted(closure(name))}: a circle")

for name, uses in sorted(tests.items()):
    if name not in design:
        continue
    for u in sorted(uses):
        if name in closure(u):
            bad.append(f"the tests of {name} link {u}, which uses {name}: a test above its module")
        elif u not in design[name][2]:
            bad.append(f"{design_md}:{design[name][3]}: the tests of {name} link {u}, which the table does not give them")

def floor(name, memo={}):
    if name not in memo:
        memo[name] = 1 + max((floor(u) for u in built[name][1] if u in built), default=0)
    return memo[name]

drawn = {}
for n, line in enumerate(open(design_md), 1):
    m = re.match(r"\s*floor (\d+)\s+(.*)$", line)
    if m:
        for name in re.findall(r"[a-z_]+", m.group(2)):
            drawn[name] = (int(m.group(1)), n)
if not drawn:
    bad.append(f"{design_md}: no drawing of the floors ('floor N  module ...')")
for name in sorted(built):
    if name not in drawn:
        bad.append(f"{design_md}: module {name} is on no floor of the drawing")
    elif drawn[name][0] != floor(name):
        bad.append(f"{design_md}:{drawn[name][1]}: {name} is drawn on floor {drawn[name][0]}, "
                   f"its uses put it on floor {floor(name)}")
for name in sorted(set(drawn) - set(built)):
    bad.append(f"{design_md}:{drawn[name][1]}: the drawing has {name}, which is not built")

for b in bad:
    print("check-layering: " + b)
print(f"check-layering: {len(built)} modules, {len(tests)} test suites, {len(bad)} problems")
sys.exit(1 if bad else 0)
EOF

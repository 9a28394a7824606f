"""Floating-point operations of the instructions a program executed, counted from a callgrind
profile taken with --dump-instr=yes --compress-pos=no --compress-strings=no: each executed
instruction's count times the operations it does, read from its mnemonic in objdump's listing of
its object (bench/flops.sh runs it). Counted as peak figures count them: an add, subtract,
multiply, divide or square root is one operation a lane, a fused multiply-add two; compares,
minima and maxima, conversions, moves and bit operations count none.

Usage: python3 bench/flops.py CALLGRIND_OUT   prints {"flops": N, "instructions": N, "by_kind": {...}}
"""

import json
import re
import subprocess
import sys

ARITH = re.compile(r"^v?(add|sub|mul|div|sqrt)(s|p)(s|d)$")
FUSED = re.compile(r"^vf(n?)m(add|sub)(132|213|231)(s|p)(s|d)$")
WIDTH = {"xmm": 128, "ymm": 256, "zmm": 512}


def lanes(mnemonic_kind, precision, operands):
    """Lanes an instruction works on: one for a scalar form, else its widest register's."""
    if mnemonic_kind == "s":
        return 1
    bits = max((WIDTH[r] for r in re.findall(r"%(xmm|ymm|zmm)", operands)), default=128)
    return bits // (32 if precision == "s" else 64)


def flops_of(mnemonic, operands):
    """(operations, kind) of one execution of an instruction, or (0, None)."""
    m = ARITH.match(mnemonic)
    if m:
        return lanes(m.group(2), m.group(3), operands), m.group(1)
    m = FUSED.match(mnemonic)
    if m:
        return 2 * lanes(m.group(4), m.group(5), operands), "fma"
    return 0, None


def listing(obj):
    """{address: (mnemonic, operands)} of every instruction objdump disassembles in obj."""
    out = subprocess.run(["objdump", "-d", "--no-show-raw-insn", obj], capture_output=True, text=True)
    table = {}  # empty for code valgrind could not name (its "???"): counted as instructions only
    for line in out.stdout.splitlines():
        m = re.match(r"^\s*([0-9a-f]+):\s+(\S+)\s*(.*)$", line)
        if m:
            table[int(m.group(1), 16)] = (m.group(2), m.group(3))
    return table


def main(path):
    counts = {}  # (object, address) -> instructions executed there (exclusive)
    obj, skip = None, False
    with open(path) as f:
        for line in f:
            if line.startswith("ob="):
                obj = line[3:].strip()
            elif line.startswith("calls="):
                skip = True  # the next cost line is the call's inclusive cost
            elif line.startswith("0x"):
                if skip:
                    skip = False
                    continue
                addr, _, cost = line.split()
                key = (obj, int(addr, 16))
                counts[key] = counts.get(key, 0) + int(cost)
    tables, total, instructions, kinds = {}, 0, 0, {}
    for (o, addr), n in counts.items():
        if o not in tables:
            tables[o] = listing(o)
        instructions += n
        ins = tables[o].get(addr)
        if ins is None:
            continue
        ops, kind = flops_of(*ins)
        if ops:
            total += ops * n
            kinds[kind] = kinds.get(kind, 0) + ops * n
    print(json.dumps({"flops": total, "instructions": instructions, "by_kind": kinds}))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    main(sys.argv[1])

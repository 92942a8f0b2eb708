#!/usr/bin/env python3
"""Longest paths through the compiled code, for the bound of one slice (docs/profile.md).

usage: path_bound.py ELF FUNC [EVENT ...] [-BARRIER ...]

Reads FUNC's Thumb code (arm-none-eabi-objdump) and builds its control-flow graph, one node per
instruction. An "event" is a call to one of the EVENT functions, or an indirect call (blx rN)
when EVENT includes "blx". Any other call costs its callee's longest entry-to-return path,
found the same way (recursively, the callee without events); a call to a BARRIER function
ends no path and lets none through (the paths asked for do not call it: docs/profile.md says
why for each use). A path counts every instruction on it, those skipped by a false IT condition
included, so the figures bound the instructions executed. A loop without an event on the paths
of a figure prints "loop" for it (no length known by construction; run_qemu.sh fails on it);
code it cannot follow (a jump table, a computed branch) exits 1. Prints, in instructions (-1: no
such path):

  e2v  entry -> the first event (the call instruction included)
  e2r  entry -> return without an event
  v2v  just after an event -> the next event
  v2r  just after an event -> return
"""
import re
import subprocess
import sys

COND = "(eq|ne|cs|hs|cc|lo|mi|pl|vs|vc|hi|ls|ge|lt|gt|le|al)"
NEG = -(1 << 30)


class Fail(Exception):
    pass


def disassemble(elf):
    out = subprocess.run(["arm-none-eabi-objdump", "-d", "--no-show-raw-insn", elf],
                         check=True, capture_output=True, text=True).stdout
    funcs, cur = {}, None
    for line in out.splitlines():
        m = re.match(r"^([0-9a-f]+) <([^>]+)>:$", line)
        if m:
            cur = m.group(2)
            funcs[cur] = []
            continue
        m = re.match(r"^\s*([0-9a-f]+):\t(\S+)\s*(.*)$", line)
        if m and cur is not None:
            funcs[cur].append((int(m.group(1), 16), m.group(2), m.group(3)))
    return funcs


def target(ops):
    m = re.match(r"([0-9a-f]+) <([^>+]+)(\+0x[0-9a-f]+)?>", ops)
    if not m:
        raise Fail("unparsed branch target: " + ops)
    return int(m.group(1), 16), m.group(2), m.group(3) is None


class Analysis:
    def __init__(self, elf):
        self.funcs = disassemble(elf)
        self.e2r_cache = {}

    def callee_cost(self, name, stack):
        if name in stack:
            raise Fail("recursive call: " + name)
        if name not in self.e2r_cache:
            r = self.paths(name, set(), False, stack | {name})
            if not r["e2r"].isdigit() or int(r["e2r"]) < 0:
                raise Fail(name + ": no bounded path to its return")
            self.e2r_cache[name] = int(r["e2r"])
        return self.e2r_cache[name]

    def paths(self, fname, events, blx_event, stack=frozenset(), barriers=frozenset()):
        if fname not in self.funcs:
            raise Fail("no such function: " + fname)
        code = [i for i in self.funcs[fname] if not i[1].startswith(".")]
        index = {a: k for k, (a, _, _) in enumerate(code)}
        nodes = []  # (cost, kind, successors); kind: 'event', 'ret' or ''
        for k, (addr, mn, ops) in enumerate(code):
            nxt = [k + 1] if k + 1 < len(code) else []
            base = mn.split(".")[0]
            if base in ("bl", "blx"):
                if base == "blx" and re.match(r"r\d+|ip|lr", ops):
                    if blx_event:
                        nodes.append((1, "event", []))
                        continue
                    raise Fail(fname + ": indirect call at %x" % addr)
                _, name, whole = target(ops)
                if not whole:
                    raise Fail(fname + ": a call into the middle of %s at %x" % (name, addr))
                if name in events:
                    nodes.append((1, "event", []))
                    continue
                if name in barriers:
                    nodes.append((1, "barrier", []))
                    continue
                try:
                    nodes.append((1 + self.callee_cost(name, stack), "", nxt))
                except Fail as e:  # unbounded only if a path of a query goes through it
                    nodes.append((0, "unbounded " + str(e), nxt))
                continue
            if base in ("cbz", "cbnz"):
                t, _, _ = target(ops.split(",")[1].strip())
                nodes.append((1, "", nxt + [index[t]]))
                continue
            m = re.match("^b" + COND + "?$", base)
            if m:
                t, name, whole = target(ops)
                cond = m.group(1) not in (None, "al")
                if t not in index:  # a tail call
                    if not whole:
                        raise Fail(fname + ": a branch into the middle of %s at %x" % (name, addr))
                    if name in events:
                        raise Fail(fname + ": tail call to an event")
                    nodes.append((1 + self.callee_cost(name, stack), "ret", nxt if cond else []))
                else:
                    nodes.append((1, "", ([index[t]] + nxt) if cond else [index[t]]))
                continue
            if base.startswith("bx"):
                if ops != "lr":
                    raise Fail(fname + ": bx %s at %x" % (ops, addr))
                nodes.append((1, "ret", nxt if base != "bx" else []))
                continue
            if base.startswith("ldr") and re.match(r"pc, \[sp\], #4$", ops):  # pop {pc}
                nodes.append((1, "ret", nxt if base not in ("ldr",) else []))
                continue
            if base.startswith("tb") or re.search(r"\bpc\b", ops.split(",")[0]) and not base.startswith(("pop", "ldm")):
                raise Fail(fname + ": %s %s at %x (not analysed)" % (mn, ops, addr))
            if base.startswith(("pop", "ldm")) and re.search(r"\bpc\b", ops):
                conditional = base not in ("pop", "ldmia", "ldm")
                nodes.append((1, "ret", nxt if conditional else []))
                continue
            nodes.append((1, "", nxt))
        # reverse reachability: a loop matters only where it lies on a path to the goal
        preds = [[] for _ in nodes]
        for k, (_, kind, succ) in enumerate(nodes):
            for t in succ:
                preds[t].append(k)

        def reaching(goal):
            seen = [False] * len(nodes)
            todo = [k for k, n in enumerate(nodes) if n[1] == goal]
            for k in todo:
                seen[k] = True
            while todo:
                k = todo.pop()
                for p in preds[k]:
                    if not seen[p] and nodes[p][1] != "event":
                        seen[p] = True
                        todo.append(p)
            return seen

        def longest_to(goal):
            ok, memo, onstack = reaching(goal), {}, set()

            def longest(k):
                if not ok[k]:
                    return NEG
                if k in memo:
                    return memo[k]
                if k in onstack:
                    raise Fail(fname + ": a loop without an event at %x" % code[k][0])
                cost, kind, succ = nodes[k]
                if kind.startswith("unbounded"):
                    raise Fail(fname + ": a call at %x: %s" % (code[k][0], kind[10:]))
                onstack.add(k)
                best = cost if kind == goal else NEG  # a conditional return may also fall through
                for t in succ:
                    best = max(best, cost + longest(t))
                onstack.discard(k)
                memo[k] = best
                return best
            return longest

        out = {}
        after = [k + 1 for k, n in enumerate(nodes) if n[1] == "event" and k + 1 < len(nodes)]
        for goal, g in (("event", "v"), ("ret", "r")):
            for start, sname in (([0], "e"), (after, "v")):
                try:
                    f = longest_to(goal)
                    v = max([f(k) for k in start] + [NEG])
                    out[sname + "2" + g] = str(v) if v > 0 else "-1"
                except Fail as e:
                    out[sname + "2" + g] = "loop"
                    print("path_bound: %s2%s: %s" % (sname, g, e), file=sys.stderr)
        return {k: out[k] for k in ("e2v", "e2r", "v2v", "v2r")}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    events = {a for a in sys.argv[3:] if not a.startswith("-")}
    barriers = {a[1:] for a in sys.argv[3:] if a.startswith("-")}
    try:
        r = Analysis(sys.argv[1]).paths(sys.argv[2], events - {"blx"}, "blx" in events, barriers=frozenset(barriers))
    except Fail as e:
        print("path_bound: " + str(e), file=sys.stderr)
        sys.exit(1)
    print(" ".join("%s %s" % kv for kv in r.items()))


if __name__ == "__main__":
    main()

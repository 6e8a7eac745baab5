#!/usr/bin/env python3
"""Worst-case stack depth of each task of a board image, from the compiler's call graph.

Every board object is compiled with -fstack-usage -fcallgraph-info=su (CMakeLists.txt), so next to
each object there is a NAME.ci file: a node per function with its frame size and qualifier
(static / dynamic / bounded) and an edge per call. This script joins them, walks the graph from
each task's entry (firmware/app Application::*_entry), from the main loop, from the interrupt
handlers and from the fault path, and prints the deepest path of each:

  stack task safety bytes=N path=a>b>c
  ...
  stack worst normal=N (main loop to the scheduler + deepest task + deepest interrupt + frame)
  stack worst fault=N (the same, with the fault path instead of the interrupt)
  stack size=N margin=N

What the call graph does not show, and how it is bounded:
  - Indirect calls (virtual functions through the platform interfaces, the controller's function
    pointer seams, the scheduler's task entry). The callee's name is read from the source at the
    call's location and the call is charged with the deepest function of that name among the
    virtual overrides / seams (so `port_.write(...)` costs the deepest `virtual ... ::write`). A
    name it cannot read is charged the deepest of all of them (and listed as such).
  - Library functions compiled without -fcallgraph-info (newlib, libgcc: memcpy, __aeabi_*): their
    frames come from the image's disassembly (push / vpush / sub sp prologues), calls included.
  - Exception entry: a Cortex-M4F stacks 26 words (FPU context) plus alignment, 108 bytes.
Recursion or a dynamic frame (alloca, VLA) fails the analysis: the firmware rules forbid both. The
one re-entry allowed is the safe-state path's (GUARDED below): it sends its frames once.

Usage: stack_report.py --build DIR --elf IMAGE.elf --objdump arm-none-eabi-objdump
                       --stack-size BYTES [--report FILE] [--exclude REGEX ...]
Exit status 0 when the worst case fits the stack, 1 when not, 2 when the analysis cannot bound it.
"""
import argparse
import os
import re
import subprocess
import sys

EXCEPTION_FRAME = 108
NODE_RE = re.compile(r'node: \{ title: "([^"]+)" label: "([^"]*)"')
EDGE_RE = re.compile(r'edge: \{ sourcename: "([^"]+)" targetname: "([^"]+)"(?: label: "([^"]*)")?')
# Seams of the skill controller (firmware/skill: function pointers set by firmware/app).
# Function pointers by the name they are called through -> the functions stored in them (None: no
# target in a board image, e.g. bxCAN's register hook for tests).
POINTER_TARGETS = {
    "predict": ["network_predict"], "learn": ["network_learn"], "classify": ["rules_classify"],
    "chamfered": ["rules_chamfered"], "store": ["kb_store"], "pair": ["kb_pair"],
    "pair_at": ["kb_pair"], "g_safe_state_hook": ["safe_state_hook"], "hook_": [],
}
# The safe-state path may be entered a second time from inside itself (a contract check in the
# hook's code): enter_safe_state() calls the hook only once, so the second entry is charged
# without its indirect call, and a third is recursion.
GUARDED = r"(^|::)(enter_safe_state|contract_violation)$"
TASKS = ["safety", "ft", "control", "telemetry", "status", "heartbeat", "persist", "report"]


class Graph:
    def __init__(self):
        self.frame = {}      # title -> bytes
        self.label = {}      # title -> label (demangled name)
        self.dynamic = set()
        self.calls = {}      # title -> [(callee title, location)]
        self.by_symbol = {}  # linkage name -> title (global functions)

    def add_file(self, path):
        text = open(path, encoding="utf-8", errors="replace").read()
        for title, label in NODE_RE.findall(text):
            m = re.search(r"\\n(\d+) bytes \(([a-z, ]+)\)", label)
            name = label.split("\\n")[0]
            if m:  # a definition in this unit (declarations carry no frame)
                size = int(m.group(1))
                if title not in self.frame or size > self.frame[title]:
                    self.frame[title] = size
                self.label[title] = name
                if "dynamic" in m.group(2) and "bounded" not in m.group(2):
                    self.dynamic.add(title)
                self.by_symbol[title.split(":")[-1]] = title
            elif title not in self.label:
                self.label[title] = name
        for src, dst, loc in EDGE_RE.findall(text):
            lst = self.calls.setdefault(src, [])
            if (dst, loc) not in lst:
                lst.append((dst, loc))


def method_name(label):
    """'virtual bool ns::Cls::send(...) const' -> 'send'."""
    head = label.split("(")[0]
    return re.split(r"::|\s", head)[-1]


def called_name(loc, known, cache={}):
    """The identifier called at file:line:col, or None."""
    m = re.match(r"(.+):(\d+):(\d+)$", loc or "")
    if not m:
        return None
    path, line, col = m.group(1), int(m.group(2)), int(m.group(3))
    if path not in cache:
        try:
            cache[path] = open(path, encoding="utf-8", errors="replace").read().split("\n")
        except OSError:
            cache[path] = []
    lines = cache[path]
    if line - 1 >= len(lines):
        return None
    text = lines[line - 1]
    before = re.search(r"([A-Za-z_][A-Za-z0-9_]*)\s*$", text[:col - 1])
    if before and before.group(1) in known:
        return before.group(1)
    for name in re.findall(r"(?:\.|->)\s*([A-Za-z_][A-Za-z0-9_]*)\s*\(", text[col - 1:]):
        if name in known:
            return name
    return None


class LibraryFrames:
    """Frames of functions that have no call-graph node, from the image's disassembly; and every
    function symbol of the image with its aliases (identical code folded into one address)."""

    def __init__(self, objdump, elf):
        nm = objdump.replace("objdump", "nm")
        raw = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout.split("\n")
        dem = subprocess.run([nm, "-C", elf], check=True, capture_output=True, text=True).stdout.split("\n")
        self.symbols = {}  # mangled -> (address, demangled)
        self.at = {}       # address -> [mangled]
        for r, d in zip(raw, dem):
            f, g = r.split(" ", 2), d.split(" ", 2)
            if len(f) == 3 and f[1] in "tTwW":
                self.symbols[f[2]] = (f[0], g[2])
                self.at.setdefault(f[0], []).append(f[2])
        out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True,
                             capture_output=True, text=True).stdout
        self.frame, self.calls = {}, {}
        current = None
        for line in out.split("\n"):
            h = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
            if h:
                current = h.group(1)
                self.frame[current] = 0
                self.calls[current] = set()
                continue
            if current is None:
                continue
            ins = re.match(r"^\s+[0-9a-f]+:\s+(\S+)\s*(.*)$", line)
            if not ins:
                continue
            op, args = ins.group(1), ins.group(2)
            if op.startswith("push") or (op.startswith("stmdb") and args.startswith("sp!")):
                self.frame[current] += 4 * count_regs(args)
            elif op.startswith("vpush"):
                regs = count_regs(args)
                self.frame[current] += (8 if "d" in args.split("{")[1][:2] else 4) * regs
            elif re.match(r"^sub(w|\.w)?$", op) and re.match(r"sp,\s*(sp,\s*)?#\d+", args):
                self.frame[current] += int(re.search(r"#(\d+)", args).group(1))
            elif op in ("bl", "blx") or (op.startswith("b") and "<" in args and op not in ("bx",)):
                t = re.search(r"<([^>+]+)>", args)
                if t and t.group(1) != current:
                    self.calls[current].add(t.group(1))

def interface_methods(platform_dir):
    names = set()
    for root, _dirs, files in os.walk(platform_dir):
        for n in files:
            if n.endswith(".hpp"):
                text = open(os.path.join(root, n), encoding="utf-8").read()
                names.update(re.findall(r"virtual[^;(]*?\b([A-Za-z_][A-Za-z0-9_]*)\s*\(", text))
    return names


def count_regs(args):
    body = args[args.find("{") + 1:args.find("}")]
    n = 0
    for part in body.split(","):
        part = part.strip()
        r = re.match(r"([a-z]+)(\d+)-[a-z]+(\d+)$", part)
        n += int(r.group(3)) - int(r.group(2)) + 1 if r else (1 if part else 0)
    return n


class Analysis:
    def __init__(self, graph, lib):
        self.g, self.lib = graph, lib
        self.unresolved = set()
        self.library = {}
        self.memo = {}
        self.skip_tasks, self.task_caller = False, None  # main() sets them for the main loop
        # Possible targets of an indirect call, by name: every member function of that name in
        # the image (virtual overrides, and conservatively any other of the same name), plus the
        # functions stored in the named function pointers.
        # Every function of the image by its name (aliases included), each resolved to a function
        # the analysis has a frame for (the one of its address that has a call-graph node).
        by_name = {}
        for sym, (addr, demangled) in lib.symbols.items():
            name = method_name(demangled)
            title = next((graph.by_symbol[a] for a in lib.at[addr] if a in graph.by_symbol), None)
            if title is None:
                title = next((a for a in lib.at[addr] if a in lib.frame), sym)
            by_name.setdefault(name, set()).add(title)
        member = {method_name(d) for _a, d in lib.symbols.values() if "::" in d.split("(")[0]}
        self.indirect = {n: sorted(by_name[n]) for n in member}
        for pointer, targets in POINTER_TARGETS.items():
            self.indirect[pointer] = sorted({t for n in targets for t in by_name.get(n, ())})
        # Methods of the platform interfaces: a call of one whose name has no function in the
        # image has no target (every override is in the vtables, so it would be listed).
        for name in interface_methods(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "platform")):
            self.indirect.setdefault(name, [])
        self.known = set(self.indirect)

    def targets(self, callee, loc):
        if callee != "__indirect_call":
            return [callee]
        name = called_name(loc, self.known)
        if name is None:
            self.unresolved.add(loc)
            return sorted({t for ts in self.indirect.values() for t in ts
                           if not re.search(r"[CD][12]E", t.split(":")[-1])})  # never a constructor
        return self.indirect[name]

    def guarded(self, title):
        return re.search(GUARDED, self.short(title)) is not None

    def depth(self, title, path=()):
        """Deepest stack from entering title; returns (bytes, [titles])."""
        reentry = title in path
        if reentry and (not self.guarded(title) or path.count(title) >= 2):
            raise RecursionError(" > ".join(self.short(t) for t in path + (title,)))
        key = (title, frozenset(t for t in path if self.guarded(t)))
        if key in self.memo:
            return self.memo[key]
        g = self.g
        if title not in g.frame:
            sym = title.split(":")[-1]
            # Complete-object constructors / destructors (C1, D1) are aliases of the base ones.
            alt = re.sub(r"([CD])1E", r"\g<1>2E", sym)
            if sym not in g.by_symbol and alt in g.by_symbol:
                sym = alt
            if sym in g.by_symbol:
                return self.depth(g.by_symbol[sym], path)
            return self.library_depth(sym, path)
        if title in g.dynamic:
            raise ValueError("dynamic stack frame in " + self.short(title))
        best, best_path = 0, []
        # The call graph's edges, plus the direct branches of the function's machine code (naked
        # handlers, library calls the compiler emitted itself).
        edges = list(g.calls.get(title, []))
        for c in sorted(self.lib.calls.get(title.split(":")[-1], ())):
            edges.append((g.by_symbol.get(c, c), ""))
        for callee, loc in edges:
            if reentry and callee == "__indirect_call":
                continue  # the safe-state hook runs once: a second entry goes straight to the reset
            if callee == "__indirect_call" and self.skip_tasks and title == self.task_caller:
                continue  # the scheduler's call of a task: the task itself is added by the caller
            for t in self.targets(callee, loc):
                if callee == "__indirect_call" and (t == title or t in path):
                    continue  # an override calling the same interface on another object: one level
                if callee != "__indirect_call" and t == title:
                    raise RecursionError(" > ".join(self.short(x) for x in path + (title, t)))
                d, p = self.depth(t, path + (title,))
                if d > best:
                    best, best_path = d, p
        result = (g.frame[title] + best, [title] + best_path)
        self.memo[key] = result
        return result

    def library_depth(self, sym, path):
        """A function without a call-graph node: its frame from the disassembly, plus its calls."""
        lib = self.lib
        if sym not in lib.frame:
            return 0, [sym + "?"]
        best, best_path = 0, []
        for c in lib.calls[sym]:
            if c in path or c == sym:
                continue  # a local branch back into the chain: not deeper
            d, p = self.depth(self.g.by_symbol.get(c, c), path + (sym,))
            if d > best:
                best, best_path = d, p
        self.library[sym] = lib.frame[sym] + best
        return lib.frame[sym] + best, [sym] + best_path

    def short(self, title):
        label = self.g.label.get(title, title.split(":")[-1])
        return label.split("(")[0].replace("virtual ", "").replace("static ", "").split(" ")[-1]


def find_title(graph, pattern):
    hits = [t for t, l in graph.label.items() if t in graph.frame and re.search(pattern, l)]
    return hits[0] if hits else None


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--elf", required=True)
    ap.add_argument("--objdump", required=True)
    ap.add_argument("--stack-size", type=int, required=True)
    ap.add_argument("--report")
    ap.add_argument("--exclude", action="append", default=[r"/bench", r"/probe", r"/tests/", r"^/stack-fixture/"])
    a = ap.parse_args()

    graph = Graph()
    image = os.path.basename(a.elf).rsplit(".", 1)[0]
    files = 0
    for root, _dirs, names in os.walk(a.build):
        for n in names:
            if not n.endswith(".ci"):
                continue
            p = os.path.join(root, n)
            if any(re.search(x, "/" + os.path.relpath(p, a.build)) for x in a.exclude):
                continue
            # Image directories other than this image's hold another composition root.
            m = re.search(r"CMakeFiles/([^/]+)\.dir", p)
            if m and m.group(1).startswith("ftskill-") and m.group(1) != image:
                continue
            graph.add_file(p)
            files += 1
    if files == 0:
        print("stack: no .ci files under " + a.build + " (build with -fcallgraph-info=su)")
        return 2
    an = Analysis(graph, LibraryFrames(a.objdump, a.elf))
    lines = []
    try:
        run_once = find_title(graph, r"SchedulerCore::run_once\(")
        an.skip_tasks, an.task_caller = True, run_once
        main_path = an.depth(find_title(graph, r"^int board_main\(\)"))
        # The main loop's own depth down to the task call: board_main + step() + run_once frames.
        base = graph.frame[find_title(graph, r"^int board_main\(\)")] + graph.frame[run_once]
        an.skip_tasks = False
        tasks = {}
        for t in TASKS:
            title = find_title(graph, r"Application::%s_entry\(" % t)
            if title is None:
                print("stack: no entry for task " + t)
                return 2
            tasks[t] = an.depth(title)
            d, p = tasks[t]
            lines.append("stack task %s bytes=%d path=%s" % (t, d, ">".join(an.short(x) for x in p)))
        # Every exception handler of the image (vector table names); the fault handlers end in
        # the safe-state path and are reported as such.
        irqs, faults = {}, {}
        for sym in sorted(an.lib.frame):
            if re.search(r"(?i)handler$", sym) and not re.search(r"(?i)^reset", sym):
                d = an.depth(graph.by_symbol.get(sym, sym))
                # The fault handlers and the unclaimed-interrupt handler end in the safe state.
                (faults if re.search(r"(?i)fault|nmi|default|manage", sym) else irqs)[sym] = d
        fault = max(list(faults.values()) + [an.depth(find_title(graph, r"enter_safe_state\(\)"))])
    except RecursionError as e:
        print("stack: recursion, no bound: " + str(e))
        return 2
    except ValueError as e:
        print("stack: " + str(e))
        return 2
    for name, (d, p) in sorted(irqs.items()):
        lines.append("stack irq %s bytes=%d path=%s" % (name, d, ">".join(an.short(x) for x in p)))
    for name, (d, p) in sorted(faults.items()):
        lines.append("stack fault %s bytes=%d path=%s" % (name, d, ">".join(an.short(x) for x in p)))
    lines.append("stack fault_path bytes=%d path=%s" % (fault[0], ">".join(an.short(x) for x in fault[1])))
    lines.append("stack main_loop bytes=%d (board_main %d + run_once %d; boot path %d)" %
                 (base, graph.frame[find_title(graph, r"^int board_main\(\)")], graph.frame[run_once], main_path[0]))
    deepest_task = max(d for d, _ in tasks.values())
    deepest_irq = max([d for d, _ in irqs.values()] + [0])
    normal = max(base + deepest_task, main_path[0]) + EXCEPTION_FRAME + deepest_irq
    faulted = max(base + deepest_task, main_path[0]) + EXCEPTION_FRAME + fault[0]
    worst = max(normal, faulted)
    lines.append("stack worst normal=%d fault=%d (exception frame %d)" % (normal, faulted, EXCEPTION_FRAME))
    lines.append("stack size=%d worst=%d margin=%d" % (a.stack_size, worst, a.stack_size - worst))
    if an.library:
        lines.append("stack library frames (disassembly): " +
                     " ".join("%s=%d" % kv for kv in sorted(an.library.items())))
    if an.unresolved:
        lines.append("stack indirect calls charged the deepest of all: " + " ".join(sorted(an.unresolved)))
    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if a.report:
        with open(a.report, "w") as f:
            f.write(text)
    return 0 if worst <= a.stack_size else 1


if __name__ == "__main__":
    sys.exit(main())

"""The library's source files call one another in one direction: no file
calls a function (or names a table) of a file that calls back into it.
A registry (accel.c, material.c, light.c, integrator.c, sampler.c) lists
its entries and nothing an entry calls is in it; a format, a builder, a
render path calls down, never up. Read from the symbols of the core's
object files, as the linker sees them."""
import os
import subprocess
from collections import defaultdict
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent.parent
OBJECTS = Path(os.environ.get("RTLAB_BUILD_DIR", ROOT / "build")) / "librtlab_core.a.p"


def call_graph():
    """Each source file -> the source files whose symbols it uses."""
    defined, used = {}, defaultdict(set)
    for o in sorted(OBJECTS.glob("*.o")):
        name = o.name.removesuffix(".o").removeprefix("src_").replace("_", "/", 1)
        for line in subprocess.run(["nm", str(o)], capture_output=True, text=True, check=True).stdout.splitlines():
            parts = line.split()
            if len(parts) == 3 and parts[1] in "TDRB":
                defined[parts[2]] = name
            elif len(parts) == 2 and parts[0] == "U":
                used[name].add(parts[1])
    return {f: {defined[s] for s in syms if s in defined and defined[s] != f} for f, syms in used.items()}


def circles(graph):
    """The strongly connected components of more than one file (Tarjan)."""
    index, low, stack, on, found = {}, {}, [], set(), []

    def visit(v):
        index[v] = low[v] = len(index)
        stack.append(v), on.add(v)
        for w in graph.get(v, ()):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            part = []
            while not part or part[-1] != v:
                part.append(stack.pop())
                on.discard(part[-1])
            if len(part) > 1:
                found.append(sorted(part))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return found


def test_no_source_file_calls_back_into_one_that_calls_it():
    graph = call_graph()
    assert len(graph) > 50, f"no object files under {OBJECTS}"
    assert circles(graph) == []


def test_the_circle_finder_finds_a_circle():
    assert circles({"a.c": {"b.c"}, "b.c": {"c.c"}, "c.c": {"a.c"}, "d.c": {"a.c"}}) == [["a.c", "b.c", "c.c"]]

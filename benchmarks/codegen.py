"""The generated supervisor code (des-auv codegen): nanoseconds per P_step and the code's
size, for M/Gc and for the supervisor synthesised on G — measured in C, by a driver
compiled with the code (gcc -O2), not through Python.

    python benchmarks/codegen.py        # writes benchmarks/results/codegen.json

Each figure is the median of 5 runs of 10,000,000 calls: P_step replaying a recorded
random walk of 1,000,000 enabled events (the vehicle's case: every call a transition),
and P_step on uniformly random event ids (most of them refused: the monitor's and the
fuzzer's case).
"""

from __future__ import annotations

import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
sys.path.insert(0, str(HERE.parent))

from environment import environment, line  # noqa: E402

import des_auv  # noqa: E402
from des_auv.codegen import Generated, generate_c, write_c  # noqa: E402
from des_auv.resources import packaged_spec  # noqa: E402

CALLS = 10_000_000
WALK = 1_000_000
DRIVER = r"""
#include <stdio.h>
#include <time.h>
#include "{p}.h"
static int walk[{walk}];
static double now(void)
{{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}}
int main(void)
{{
    {p}_state s;
    unsigned long x = 88172645463325252ul, sink = 0;
    long i, r;
    int n = {p}_n_events(), k;
    double t0, taken, random;
    {p}_init(&s);
    for (i = 0; i < {walk}L; i++) {{ /* a random walk of enabled events, recorded */
        int tries;
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        k = (int)(x % (unsigned long)n);
        for (tries = 0; tries < n && !{p}_enabled(&s, k); tries++) {{ k = (k + 1) % n; }}
        walk[i] = k;
        (void){p}_step(&s, k);
    }}
    t0 = now();
    for (r = 0; r < {calls}L / {walk}L; r++) {{ /* ... replayed: every call a transition */
        {p}_init(&s);
        for (i = 0; i < {walk}L; i++) {{
            sink += (unsigned long)({p}_step(&s, walk[i]) + 2);
        }}
    }}
    taken = now() - t0;
    {p}_init(&s);
    t0 = now();
    for (i = 0; i < {calls}L; i++) {{ /* any id: most are refused */
        x ^= x << 13; x ^= x >> 7; x ^= x << 17;
        sink += (unsigned long)({p}_step(&s, (int)(x % (unsigned long)(n + 2)) - 1) + 2);
    }}
    random = now() - t0;
    printf("%.4f %.4f %lu\n", taken, random, sink % 7ul);
    return 0;
}}
"""


def _probe_enabled_cost(g: Generated, folder: Path) -> dict[str, float]:
    write_c(g, folder)
    (folder / "bench.c").write_text(DRIVER.format(p=g.prefix, calls=CALLS, walk=WALK))
    exe = folder / "bench"
    subprocess.run(["gcc", "-std=c99", "-O2", "-D_POSIX_C_SOURCE=199309L", "-o", str(exe),
                    str(folder / f"{g.prefix}.c"), str(folder / "bench.c")], check=True)
    walks, randoms = [], []
    for _ in range(5):
        out = subprocess.run([str(exe)], capture_output=True, text=True, check=True).stdout
        w, r, _ = out.split()
        walks.append(float(w))
        randoms.append(float(r))
    obj = folder / f"{g.prefix}.o"
    subprocess.run(["gcc", "-std=c99", "-O2", "-c", "-o", str(obj),
                    str(folder / f"{g.prefix}.c")], check=True)
    size = subprocess.run(["size", str(obj)], capture_output=True, text=True,
                          check=True).stdout.split("\n")[1].split()
    return {
        "ns_per_taken_step": round(statistics.median(walks) / CALLS * 1e9, 1),
        "ns_per_random_step": round(statistics.median(randoms) / CALLS * 1e9, 1),
        "text_bytes": int(size[0]), "data_bytes": int(size[1]),
        "source_bytes": len(g.source.encode()) + len(g.header.encode()),
        "states": g.states, "transitions": g.transitions, "events": g.events,
        "reads_per_step": g.reads_per_step,
    }


def main() -> int:
    Gc = des_auv.load_packaged("Gc")
    M = des_auv.load_supervisor(packaged_spec("M"))
    G = des_auv.load_packaged("G")
    spec = des_auv.algorithms.patterns.pattern_spec(G.event_objects, ["s12", "s24", "s41"], 2)
    cases = {"M/Gc": generate_c(Gc, M, prefix="mgc"),
             "supcon(G, pattern ≤ 2)": generate_c(G, des_auv.supcon(G, spec), prefix="syn")}
    env = environment()
    print(line(env))
    out: dict[str, object] = {"environment": env, "calls": CALLS, "results": {}}
    with tempfile.TemporaryDirectory() as tmp:
        for name, g in cases.items():
            r = _probe_enabled_cost(g, Path(tmp))
            out["results"][name] = r  # type: ignore[index]
            print(f"{name}: {r['ns_per_taken_step']} ns a P_step taken, "
                  f"{r['ns_per_random_step']} ns a random P_step; {r['text_bytes']} B text "
                  f"+ {r['data_bytes']} B data; {r['states']} states")
    (HERE / "results" / "codegen.json").write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

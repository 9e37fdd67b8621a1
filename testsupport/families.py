"""Scalable families of component sets for the symbolic and compositional engines
(benchmarks/families re-exports them and writes them as modules; the tests use them from
here: what tests and benchmarks share lives in testsupport/).

Each generator returns a :class:`Family`: the plants, the specifications, and what is
known about the product in closed form (reachable states, the supervisor's size, the
verdict), so that the engines are checked against arithmetic where it exists and against
the explicit engine where the product fits (tests/test_families.py).

- :func:`transfer_line` — Wonham's small factory scaled: N machines idle –s_i→ working
  –f_i→ idle (s controllable, f not) and N−1 buffers of capacity C as specifications.
  Reachable states of machines ‖ buffers: 2^N (C+1)^(N−1); supcon: 2 (2C+1)^(N−1) states
  (buffer i plus machine i's work in progress never above C).
- :func:`philosophers` — Dijkstra's dining philosophers, N philosophers and N forks in a
  ring: think –l_i (left fork)→ hungry –r_i (right fork)→ eat –p_i (put both)→ think.
  Reachable states: trace(A^N) with A the 3×3 matrix of which neighbouring philosopher
  states can coexist (philosopher i eating holds fork i+1, so i+1 may only think); the
  product blocks, and l_1 … l_N (everyone holds the left fork) is a deadlock.
- :func:`agv_zones` — automated guided vehicles on routes through shared zones, each zone
  a mutual-exclusion automaton (free, or held by one vehicle); vehicles that cross a
  stretch of zones in opposite directions can deadlock.
- :func:`cat_mouse_tower` — our tower after Wonham's cat and mouse: F floors of five
  rooms, k cats and k mice moving through one-way doors and up and down a staircase
  (room 4 of floor f to room 0 of floor f+1; cats come down it uncontrollably), and one
  specification per room: never a cat and a mouse in it at once.

``python -m benchmarks.families NAME SIZE… -o FILE.wmod`` writes one as a Waters module
(plants and specifications with their kinds) for ``des-auv check/synth``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from des_auv import Automaton, Event

__all__ = ["Family", "transfer_line", "philosophers", "agv_zones", "cat_mouse_tower",
           "philosophers_reachable", "FAMILIES", "module_text"]


@dataclass
class Family:
    name: str
    plants: list[Automaton]
    specs: list[Automaton] = field(default_factory=list)
    reachable: int | None = None  # states of the reachable product (closed form)
    supcon_states: int | None = None  # states of supcon(plants, specs) (closed form)
    nonblocking: bool | None = None  # of plants ‖ specs, when known
    witness_hint: list[str] | None = None  # a known string to a blocking state

    @property
    def components(self) -> list[Automaton]:
        return self.plants + self.specs


def transfer_line(n: int, capacity: int = 1) -> Family:
    if n < 1 or capacity < 1:
        raise ValueError("a transfer line needs n >= 1 machines and capacity >= 1")
    machines = [Automaton(["I", "W"], [Event(f"s{i}", controllable=True), Event(f"f{i}")],
                          [("I", f"s{i}", "W"), ("W", f"f{i}", "I")], "I", ["I"],
                          name=f"M{i}") for i in range(1, n + 1)]
    buffers = []
    for i in range(1, n):
        states = [str(k) for k in range(capacity + 1)]
        trans = [(str(k), f"f{i}", str(k + 1)) for k in range(capacity)]
        trans += [(str(k + 1), f"s{i + 1}", str(k)) for k in range(capacity)]
        buffers.append(Automaton(states, [Event(f"f{i}"), Event(f"s{i + 1}", controllable=True)],
                                 trans, "0", ["0"], name=f"B{i}"))
    return Family(f"transfer_line({n}, {capacity})", machines, buffers,
                  reachable=2 ** n * (capacity + 1) ** (n - 1),
                  supcon_states=2 * (2 * capacity + 1) ** (n - 1), nonblocking=True)


def philosophers_reachable(n: int) -> int:
    """trace(A^n), A[a][b] = 1 when philosopher i in state a and i+1 in state b can hold
    their forks at once (states think, hungry with the left fork, eating)."""
    a = [[1, 1, 1], [1, 1, 1], [1, 0, 0]]
    p = [[int(i == j) for j in range(3)] for i in range(3)]
    for _ in range(n):
        p = [[sum(p[i][k] * a[k][j] for k in range(3)) for j in range(3)] for i in range(3)]
    return sum(p[i][i] for i in range(3))


def philosophers(n: int) -> Family:
    if n < 2:
        raise ValueError("the dining philosophers need n >= 2")
    plants = []
    for i in range(n):
        plants.append(Automaton(
            ["think", "hungry", "eat"],
            [Event(f"l{i}", controllable=True), Event(f"r{i}", controllable=True),
             Event(f"p{i}")],
            [("think", f"l{i}", "hungry"), ("hungry", f"r{i}", "eat"),
             ("eat", f"p{i}", "think")], "think", ["think"], name=f"Phil{i}"))
    for j in range(n):
        left = (j - 1) % n  # the philosopher for whom fork j is the right fork
        plants.append(Automaton(
            ["free", "left", "right"],
            [Event(f"l{j}", controllable=True), Event(f"p{j}"),
             Event(f"r{left}", controllable=True), Event(f"p{left}")],
            [("free", f"l{j}", "left"), ("left", f"p{j}", "free"),
             ("free", f"r{left}", "right"), ("right", f"p{left}", "free")],
            "free", ["free"], name=f"Fork{j}"))
    # interleave philosopher i with fork i (the natural ring order)
    ordered = [c for pair in zip(plants[:n], plants[n:], strict=True) for c in pair]
    return Family(f"philosophers({n})", ordered, [], reachable=philosophers_reachable(n),
                  nonblocking=False, witness_hint=[f"l{i}" for i in range(n)])


def agv_zones(agvs: int, zones: int, length: int = 3) -> Family:
    """``agvs`` vehicles on a line of ``zones`` zones; vehicle a drives through ``length``
    consecutive zones starting at zone (a·(zones−length)) // max(agvs−1, 1), vehicles of
    even index left to right, odd right to left, then home and round again."""
    if agvs < 1 or zones < 1 or not 1 <= length <= zones:
        raise ValueError("agv_zones needs agvs >= 1, zones >= 1, 1 <= length <= zones")
    routes: list[list[int]] = []
    for a in range(agvs):
        start = (a * (zones - length)) // max(agvs - 1, 1)
        route = list(range(start, start + length))
        routes.append(route if a % 2 == 0 else route[::-1])
    plants = []
    holders: list[list[tuple[int, str, str]]] = [[] for _ in range(zones)]
    for a, route in enumerate(routes):
        states = ["home"] + [f"z{z}" for z in route]
        events = [Event(f"a{a}_z{z}", controllable=True) for z in route] + [Event(f"a{a}_home")]
        trans = [("home", f"a{a}_z{route[0]}", f"z{route[0]}")]
        for x, y in zip(route, route[1:], strict=False):
            trans.append((f"z{x}", f"a{a}_z{y}", f"z{y}"))
        trans.append((f"z{route[-1]}", f"a{a}_home", "home"))
        plants.append(Automaton(states, events, trans, "home", ["home"], name=f"AGV{a}"))
        for j, z in enumerate(route):
            leave = f"a{a}_z{route[j + 1]}" if j + 1 < len(route) else f"a{a}_home"
            holders[z].append((a, f"a{a}_z{z}", leave))
    specs = []
    ctrl = {e.name: e.controllable for p in plants for e in p.event_objects}
    for z in range(zones):
        if not holders[z]:
            continue
        states = ["free"] + [f"a{a}" for a, _, _ in holders[z]]
        evs: list[Event] = []
        trans = []
        for a, enter, leave in holders[z]:
            evs += [Event(enter, controllable=ctrl[enter]), Event(leave, controllable=ctrl[leave])]
            trans += [("free", enter, f"a{a}"), (f"a{a}", leave, "free")]
        specs.append(Automaton(states, evs, trans, "free", ["free"], name=f"Zone{z}"))
    return Family(f"agv_zones({agvs}, {zones}, {length})", plants, specs)


CAT_DOORS = [(0, 1), (1, 2), (2, 0), (1, 3), (3, 4), (4, 0)]
MOUSE_DOORS = [(0, 2), (2, 1), (1, 0), (0, 4), (4, 3), (3, 0)]


def cat_mouse_tower(floors: int, animals: int = 1) -> Family:
    """``animals`` cats start in room 2 of floor 0, as many mice in room 3 of the top
    floor; marked: everyone back where they started."""
    if floors < 1 or animals < 1:
        raise ValueError("cat_mouse_tower needs floors >= 1 and animals >= 1")
    rooms = [(f, r) for f in range(floors) for r in range(5)]

    def room(f: int, r: int) -> str:
        return f"f{f}r{r}"

    def moves(doors: list[tuple[int, int]]) -> list[tuple[tuple[int, int], tuple[int, int], bool]]:
        out = [((f, a), (f, b), False) for f in range(floors) for a, b in doors]
        for f in range(floors - 1):
            out += [((f, 4), (f + 1, 0), False), ((f + 1, 0), (f, 4), True)]  # up, down
        return out

    plants: list[Automaton] = []
    door_events: dict[tuple[int, int], list[tuple[str, int]]] = {x: [] for x in rooms}
    for kind, doors, home in (("cat", CAT_DOORS, (0, 2)),
                              ("mouse", MOUSE_DOORS, (floors - 1, 3))):
        for k in range(animals):
            who = f"{kind}{k}"
            evs, trans = [], []
            for n, (x, y, down) in enumerate(moves(doors)):
                name = f"{who}_{n}"
                uncontrollable = down and kind == "cat"
                evs.append(Event(name, controllable=not uncontrollable))
                trans.append((room(*x), name, room(*y)))
                sign = 1 if kind == "cat" else 2  # +cat / +mouse; negative: leaving
                door_events[y].append((name, sign))
                door_events[x].append((name, -sign))
            plants.append(Automaton([room(*x) for x in rooms], evs, trans, room(*home),
                                    [room(*home)], name=who.capitalize()))
    specs = []
    ctrl = {e.name: e.controllable for p in plants for e in p.event_objects}
    for x in rooms:
        start_c = animals if x == (0, 2) else 0
        start_m = animals if x == (floors - 1, 3) else 0
        counts = [(c, 0) for c in range(animals + 1)] + [(0, m) for m in range(1, animals + 1)]
        label = {s: f"c{s[0]}m{s[1]}" for s in counts}
        trans = []
        for c, m in counts:
            for name, sign in door_events[x]:
                dc = 1 if sign == 1 else -1 if sign == -1 else 0
                dm = 1 if sign == 2 else -1 if sign == -2 else 0
                t = (c + dc, m + dm)
                if t in label:
                    trans.append((label[(c, m)], name, label[t]))
        evs = [Event(name, controllable=ctrl[name]) for name, _ in door_events[x]]
        start = label[(start_c, start_m)]
        specs.append(Automaton([label[s] for s in counts], evs, trans, start, [start],
                               name=f"Room_{room(*x)}"))
    return Family(f"cat_mouse_tower({floors}, {animals})", plants, specs)


FAMILIES = {"transfer_line": transfer_line, "philosophers": philosophers,
            "agv_zones": agv_zones, "cat_mouse_tower": cat_mouse_tower}


def module_text(fam: Family) -> str:
    """The family as a Waters module: plants as PLANT, specifications as SPEC."""
    from des_auv.io.wmod import generate_wmod

    comps = {a.name: ("PLANT", a) for a in fam.plants}
    comps.update({a.name: ("SPEC", a) for a in fam.specs})
    return generate_wmod(comps, fam.name.split("(")[0])

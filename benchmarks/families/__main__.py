"""python -m benchmarks.families NAME SIZE… -o FILE.wmod: write a family as a Waters
module (plants as PLANT, specifications as SPEC components)."""

from __future__ import annotations

import argparse
import inspect
import sys

from . import FAMILIES, module_text


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.families",
                                description="write a scalable family as a Waters module")
    p.add_argument("family", choices=sorted(FAMILIES))
    p.add_argument("sizes", nargs="+", type=int, help="the generator's integer arguments")
    p.add_argument("-o", "--output", required=True, help="the .wmod file to write")
    args = p.parse_args(argv)
    make = FAMILIES[args.family]
    try:
        fam = make(*args.sizes)
    except (TypeError, ValueError) as exc:
        p.error(f"{args.family}{inspect.signature(make)}: {exc}")
    with open(args.output, "w", encoding="utf-8") as f:
        f.write(module_text(fam))
    sys.stdout.write(f"{args.output}: {fam.name}, {len(fam.plants)} plants, "
                     f"{len(fam.specs)} specifications\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

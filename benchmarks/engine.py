"""Every row of issue 12 in one run, each as a ratio to its baseline.

Run from the repository root::

    python benchmarks/engine.py                  # best of 5, chains to N = 128 (minutes)
    python benchmarks/engine.py --repeat 3 --sizes 2 8 32
    python benchmarks/engine.py --all            # also the report and the simulations

It prints the formulation table of ``formulation.py`` (motovert against Kane's and
Lagrange's methods, first call and best, growth exponent) and the rows of
``first_calls.py`` (first frequency response, cold start, numeric over 10^5 sets); with
``--all`` also ``report.py`` (the report, figures in children against all in one
process) and ``simulate.py`` (linear and nonlinear simulation against
``control.forced_response`` and plain ``solve_ivp``), so every row of the table in
``benchmarks/README.md`` comes from one run.
"""

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import first_calls  # noqa: E402
import formulation  # noqa: E402


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--sizes", type=int, nargs="*", default=list(formulation.SIZES))
    parser.add_argument("--mechanics-max", type=int, default=32)
    parser.add_argument("--all", action="store_true",
                        help="also the report and the simulation rows (many minutes)")
    args = parser.parse_args(argv)
    formulation.main(tuple(args.sizes), args.repeat, args.mechanics_max)
    print()
    first_calls.main(args.repeat)
    if args.all:
        import report
        import simulate

        print()
        report.main(["--repeat", str(max(args.repeat, 3))])
        print()
        simulate.main(["--repeat", str(max(args.repeat, 5))])


if __name__ == "__main__":
    main()

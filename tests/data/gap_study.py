"""The cost of missing values to the relevance recommender, over fresh seeds.

For each experiment and seed: `slhap generate-moves` (12 demonstrations), then
`original_format.py` writes them in the original recorder's format with and without gaps,
`slhap import-snapshots` reads both, and `slhap recommend FILE --counts 2..12 --draws D`
ranks random subsets of each: the file without gaps, and the file with gaps under each gap
rule (`carry`, the default; `correct`; `plain`). Prints, per experiment, the expected
template's mean win fraction per demonstration count for each, and per seed the figures
with 3 demonstrations.

Usage: python gap_study.py [--seeds 21-30] [--draws 200] [--experiments arm-relative,...]
           [--slhap target/release/slhap] [--work DIR]
"""

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

HERE = Path(__file__).resolve().parent
RULES = ("carry", "correct", "plain")


def run(*cmd):
    r = subprocess.run([str(c) for c in cmd], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"{' '.join(map(str, cmd))}: exit {r.returncode}\n{r.stderr}")
    return r.stdout


def seeds_of(text):
    if "-" in text:
        a, b = text.split("-")
        return list(range(int(a), int(b) + 1))
    return [int(s) for s in text.split(",")]


def wins(slhap, mcap, experiment, draws, rule):
    out = run(slhap, "recommend", mcap, "--counts", "2..12", "--draws", draws, "--experiment", experiment, "--gap-rule", rule, "--json")
    d = json.loads(out)
    return {r["demonstrations"]: r["win_fraction"] for r in d["rows"] if r["measure"] == "entropy"}


def main():
    a = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    a.add_argument("--seeds", default="21-30")
    a.add_argument("--draws", type=int, default=200)
    a.add_argument("--experiments", default="base-absolute,base-relative,arm-absolute,arm-relative")
    a.add_argument("--slhap", default=str(HERE.parent.parent / "target" / "release" / "slhap"))
    a.add_argument("--work", default=None)
    args = a.parse_args()
    work = Path(args.work or tempfile.mkdtemp(prefix="gap_study_"))
    seeds = seeds_of(args.seeds)
    for e in args.experiments.split(","):
        table = {k: [] for k in ("complete",) + RULES}
        per_seed = []
        for s in seeds:
            d = work / f"{e}_{s}"
            d.mkdir(parents=True, exist_ok=True)
            run(args.slhap, "generate-moves", "--experiment", e, "--demos", 12, "--seed", s, "--out", d / "moves.mcap")
            run(sys.executable, HERE / "original_format.py", d / "moves.mcap", d, "--seed", s)
            run(args.slhap, "import-snapshots", d / "initial.json", d / "final.json", "--out", d / "gaps.mcap")
            run(args.slhap, "import-snapshots", d / "complete_initial.json", d / "complete_final.json", "--out", d / "complete.mcap")
            row = {"complete": wins(args.slhap, d / "complete.mcap", e, args.draws, "carry")}
            for rule in RULES:
                row[rule] = wins(args.slhap, d / "gaps.mcap", e, args.draws, rule)
            for k, v in row.items():
                table[k].append(v)
            per_seed.append((s, row))
            print(f"{e} seed {s}: with 3 demonstrations " + ", ".join(f"{k} {100 * v[3]:.1f}%" for k, v in row.items()), flush=True)
        counts = sorted(table["complete"][0])
        print(f"\n{e}: expected template's mean win % over seeds {args.seeds} ({args.draws} draws per count), entropy")
        print(f"{'demos':>5} " + " ".join(f"{k:>9}" for k in table))
        for n in counts:
            print(f"{n:>5} " + " ".join(f"{100 * sum(r[n] for r in rows) / len(rows):>8.1f}%" for rows in table.values()))
        print()


if __name__ == "__main__":
    main()

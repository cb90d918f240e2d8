#!/usr/bin/env python3
"""Flight-by-flight agreement of two dispersal ensembles flown on the same
draws (the error budget of `samara disperse --accuracy fast` in
docs/PERFORMANCE.md):

    python3 scripts/compare_landings.py REFERENCE_DIR OTHER_DIR

Prints the median, 99th and 99.9th percentile and largest |r' - r|/r over
the flights that landed in both, the share of flights whose outcome or
landing differs, and the relative change of the kernel's mean, 90th and 99th
percentile distance. Standard library only.
"""

import csv
import sys


def landings(folder):
    with open(f"{folder}/landings.csv", newline="") as f:
        return {r["wind.seed"]: r for r in csv.DictReader(f)}


def quantile(sorted_xs, q):
    """The same rule as samara's: linear between order statistics."""
    if not sorted_xs:
        return float("nan")
    pos = q * (len(sorted_xs) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(sorted_xs) - 1)
    return sorted_xs[lo] + (pos - lo) * (sorted_xs[hi] - sorted_xs[lo])


def main(ref_dir, other_dir):
    ref, other = landings(ref_dir), landings(other_dir)
    if ref.keys() != other.keys():
        sys.exit("the two ensembles do not fly the same flights (wind.seed differs)")
    rel, differ = [], 0
    for k, a in ref.items():
        b = other[k]
        if (a["outcome"], a["landed"]) != (b["outcome"], b["landed"]):
            differ += 1
        if a["landed"] == "true" and b["landed"] == "true":
            r = float(a["distance"])
            rel.append(abs(float(b["distance"]) - r) / r)
    rel.sort()
    n = len(ref)
    print(f"flights: {n}, landed in both: {len(rel)}, other outcome: {differ} ({100 * differ / n:.3f} %)")
    print(
        "|dr|/r: median {:.2e}, 99 % {:.2e}, 99.9 % {:.2e}, largest {:.2e}".format(
            quantile(rel, 0.5), quantile(rel, 0.99), quantile(rel, 0.999), rel[-1]
        )
    )

    def kernel(rows):
        d = sorted(float(r["distance"]) for r in rows.values() if r["landed"] == "true")
        return sum(d) / len(d), quantile(d, 0.9), quantile(d, 0.99)

    for name, x, y in zip(["mean", "90 %", "99 %"], kernel(ref), kernel(other)):
        print(f"kernel {name}: {x:.3f} and {y:.3f} ({100 * (y - x) / x:+.3f} %)")


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])

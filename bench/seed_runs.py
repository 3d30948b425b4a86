"""bench/seed_runs.py — what bench/g1_seeds.py and bench/hubo_seeds.py share: the seed lists
and their command line (`--seeds 1-20,25 --tuned 1`, the other arguments go to `plexus run`).
"""


def seeds_of(text):
    """'1-3,7' -> [1, 2, 3, 7]."""
    out = []
    for part in text.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        elif part:
            out.append(int(part))
    return out


def parse_args(argv, default_seeds):
    """(seeds, tuned seeds, the arguments left for plexus run)."""
    seeds, tuned, extra = list(default_seeds), {1}, []
    i = 0
    while i < len(argv):
        if argv[i] == "--seeds":
            seeds = seeds_of(argv[i + 1])
            i += 2
        elif argv[i] == "--tuned":
            tuned = set(seeds_of(argv[i + 1]))
            i += 2
        else:
            extra.append(argv[i])
            i += 1
    return seeds, tuned, extra

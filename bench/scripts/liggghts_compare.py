#!/usr/bin/python3
"""Helpers of compare_liggghts.sh (dempack against LIGGGHTS 3.8 on one initial state).

  liggghts_compare.py start DIR [--seed N]
      writes DIR/start.txt (bed: `id x y z r`, `# box ...`) and DIR/velocities.txt
      (`id vx vy vz wx wy wz`): the trajectory test's initial state (see make_start); and
      DIR/start_ulp.txt, the same bed with every coordinate moved by one unit in the last place
      (the round-off twin: how fast the dynamics itself amplifies a round-off difference).
  liggghts_compare.py diff DEMPACK_DUMP LIGGGHTS_DUMP [--same-ids]
      prints one JSON object: the largest |x_d - x_l| / R and |omega_d - omega_l| over the
      particles (dempack's ids are LIGGGHTS' minus 1, bed_to_liggghts.py, unless --same-ids: two
      dempack dumps), and the largest |omega|.
  liggghts_compare.py packing-table DIR "1 2 3"
      prints the packing table (Markdown) of compare_liggghts.sh's DIR/seed<S>/{dempack,liggghts}/
      (their `dempack analyze` summaries and final dumps).
  liggghts_compare.py ci A1 A2 ... -- B1 B2 ...
      prints the mean and 95% half-width (Student t) of A, of B and of the paired difference B - A.

Standard library only, so that it runs wherever python3 does.
"""
import json
import math
import random
import sys

# Two-sided 95% quantiles of Student's t, t_{0.975, df}, df = 1..10 (a property of the
# distribution, not of any result).
T975 = [12.706205, 4.302653, 3.182446, 2.776445, 2.570582, 2.446912, 2.364624, 2.306004, 2.262157, 2.228139]


def make_start(seed):
    """A small, busy initial state: 7 x 7 x 6 spheres (R uniform in [72, 78] um) on a cubic
    lattice whose spacing leaves gaps of 0.3 to 12.3 um between neighbours and between the outer
    spheres and the side and bottom walls, each with a random velocity (components N(0, 0.2) m/s)
    and spin (components N(0, 2000) rad/s, a surface speed like the velocity). The box is 8 spacings
    high, so the top layers have room to fly and fall. Within a few thousand steps of 1e-8 s almost
    every sphere has hit a neighbour or a wall; the random spins and tangential velocities make
    contacts slide and roll, which exercises tangential history, the Coulomb cap and CDT rolling."""
    rng = random.Random(seed)
    r_max = 78e-6
    a = 2 * r_max + 0.3e-6            # lattice spacing, m
    nx, ny, nz = 7, 7, 6
    box = (0.0, nx * a, 0.0, ny * a, 0.0, 8 * a)
    rows = []
    for k in range(nz):
        for j in range(ny):
            for i in range(nx):
                r = rng.uniform(72e-6, 78e-6)
                x = ((i + 0.5) * a, (j + 0.5) * a, (k + 0.5) * a)
                v = tuple(rng.gauss(0.0, 0.2) for _ in range(3))
                w = tuple(rng.gauss(0.0, 2000.0) for _ in range(3))
                rows.append((len(rows), x, r, v, w))
    return box, rows


def write_start(directory, seed):
    box, rows = make_start(seed)
    with open(directory + "/start.txt", "w") as f:
        f.write("# compare_liggghts.sh trajectory start (liggghts_compare.py, seed %d)\n" % seed)
        f.write("# id x y z r (m)\n# box %.17g %.17g %.17g %.17g %.17g %.17g\n" % box)
        for (i, x, r, _, _) in rows:
            f.write("%d %.17g %.17g %.17g %.17g\n" % (i, x[0], x[1], x[2], r))
    with open(directory + "/start_ulp.txt", "w") as f:
        f.write("# the start of start.txt with every coordinate one ulp larger (liggghts_compare.py)\n")
        f.write("# id x y z r (m)\n# box %.17g %.17g %.17g %.17g %.17g %.17g\n" % box)
        for (i, x, r, _, _) in rows:
            y = [math.nextafter(c, math.inf) for c in x]
            f.write("%d %.17g %.17g %.17g %.17g\n" % (i, y[0], y[1], y[2], r))
    with open(directory + "/velocities.txt", "w") as f:
        f.write("# id vx vy vz (m/s) wx wy wz (rad/s)\n")
        for (i, _, _, v, w) in rows:
            f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % (i, *v, *w))
    print("%.17g %.17g %.17g %.17g %.17g %.17g" % box)


def read_dump(path, id_offset):
    """Last snapshot of a LIGGGHTS-style dump custom: {id: dict of columns}; ids shifted by id_offset."""
    with open(path) as f:
        lines = f.read().split("\n")
    start = max(k for k, s in enumerate(lines) if s.startswith("ITEM: ATOMS"))
    cols = lines[start].split()[2:]
    atoms = {}
    for s in lines[start + 1:]:
        t = s.split()
        if not t:
            continue
        row = dict(zip(cols, map(float, t)))
        atoms[int(row["id"]) + id_offset] = row
    return atoms


def diff(dempack_dump, liggghts_dump, same_ids=False):
    d = read_dump(dempack_dump, 0)
    lg = read_dump(liggghts_dump, 0 if same_ids else -1)
    if sorted(d) != sorted(lg):
        raise SystemExit("the dumps hold different particles (%d and %d)" % (len(d), len(lg)))
    dx_r = dw = w_max = 0.0
    for i, a in d.items():
        b = lg[i]
        dx = math.sqrt(sum((a[c] - b[c]) ** 2 for c in ("x", "y", "z")))
        dx_r = max(dx_r, dx / a["radius"])
        dw = max(dw, math.sqrt(sum((a[c] - b[c]) ** 2 for c in ("omegax", "omegay", "omegaz"))))
        w_max = max(w_max, math.sqrt(sum(a[c] ** 2 for c in ("omegax", "omegay", "omegaz"))))
    print(json.dumps({"particles": len(d), "max_dx_over_r": dx_r, "max_domega": dw, "max_omega": w_max}))


def mean_ci(v):
    n = len(v)
    m = sum(v) / n
    if n < 2:
        return m, float("nan")
    s = math.sqrt(sum((x - m) ** 2 for x in v) / (n - 1))
    return m, T975[n - 2] * s / math.sqrt(n)


def ci(argv):
    k = argv.index("--")
    a = [float(x) for x in argv[:k]]
    b = [float(x) for x in argv[k + 1:]]
    out = {"a": mean_ci(a), "b": mean_ci(b)}
    if len(a) == len(b):
        out["paired_b_minus_a"] = mean_ci([y - x for x, y in zip(a, b)])
    print(json.dumps(out))


def packing_table(p, seeds):
    def analysis(code, s):
        v = json.load(open("%s/seed%s/%s/analysis/summary.json" % (p, s, code)))
        return v.get("analysis", v)

    def get(code, s, path):
        v = analysis(code, s)
        for k in path:
            v = v[k]
        return float(v)

    def mean_speed(code, s):
        # The final dump is the one with the largest step.
        import glob
        dumps = glob.glob("%s/seed%s/%s/%s.*.dump" % (p, s, code, code))
        last = max(dumps, key=lambda f: int(f.rsplit(".", 2)[-2]))
        atoms = read_dump(last, 0).values()
        return sum(math.sqrt(a["vx"] ** 2 + a["vy"] ** 2 + a["vz"] ** 2) for a in atoms) / len(atoms)

    rows = [("bed porosity", lambda c, s: get(c, s, ("porosity", "bed", "porosity")), "%.4f"),
            ("bulk porosity", lambda c, s: get(c, s, ("porosity", "bulk", "porosity")), "%.4f"),
            ("coordination number (pairs, d < 1.01 (r_i + r_j))", lambda c, s: get(c, s, ("coordination", "mean")), "%.3f"),
            ("RDF first peak r/d (bin 0.02 d)", lambda c, s: get(c, s, ("rdf", "first_peak_r_over_d")), "%.3f"),
            ("mean net contact force per particle (N)", lambda c, s: get(c, s, ("forces", "net_per_particle", "mean_N")), "%.4g"),
            ("mean speed at the stop (m/s)", mean_speed, "%.3g")]
    print("| quantity | LIGGGHTS 3.8 (95% CI) | dempack (95% CI) | dempack - LIGGGHTS, paired (95% CI) | per seed L / d |")
    print("| --- | --- | --- | --- | --- |")
    for name, value, fmt in rows:
        a = [value("liggghts", s) for s in seeds]
        b = [value("dempack", s) for s in seeds]
        f = lambda m: (fmt + " ± " + fmt) % m
        per = ", ".join((fmt + " / " + fmt) % (x, y) for x, y in zip(a, b))
        paired = mean_ci([y - x for x, y in zip(a, b)])
        print("| %s | %s | %s | %s | %s |" % (name, f(mean_ci(a)), f(mean_ci(b)), f(paired), per))


def main(argv):
    if len(argv) >= 3 and argv[1] == "start":
        seed = int(argv[argv.index("--seed") + 1]) if "--seed" in argv else 1
        write_start(argv[2], seed)
    elif len(argv) in (4, 5) and argv[1] == "diff":
        diff(argv[2], argv[3], "--same-ids" in argv[4:])
    elif len(argv) == 4 and argv[1] == "packing-table":
        packing_table(argv[2], argv[3].split())
    elif len(argv) >= 3 and argv[1] == "ci":
        ci(argv[2:])
    else:
        sys.stderr.write(__doc__)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

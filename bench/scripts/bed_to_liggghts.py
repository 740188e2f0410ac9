#!/usr/bin/python3
"""Writes a dempack bed (text: `id x y z r` or `x y z r`, '#' comments, `# box xlo xhi ylo yhi zlo zhi`)
as a LIGGGHTS/LAMMPS data file (atom_style granular: id type diameter density x y z), so that
LIGGGHTS starts from exactly the bed dempack times.

usage: bed_to_liggghts.py BED OUT.data [--density 7870] [--velocities FILE]

--velocities FILE: `id vx vy vz wx wy wz` per line (m/s, rad/s; ids as in BED, '#' comments), the
initial velocities and spins (`dempack bench --velocities` reads the same file); written as the
data file's Velocities section (atom_style granular: id vx vy vz omegax omegay omegaz).
LIGGGHTS ids are BED's ids + 1 (LIGGGHTS numbers atoms from 1).
"""
import sys


def main(argv):
    if len(argv) < 3:
        sys.stderr.write(__doc__)
        return 2
    bed, out = argv[1], argv[2]
    density = 7870.0
    if "--density" in argv:
        density = float(argv[argv.index("--density") + 1])
    velocities = []
    if "--velocities" in argv:
        with open(argv[argv.index("--velocities") + 1]) as f:
            for line in f:
                t = line.split("#")[0].split()
                if t:
                    velocities.append((int(t[0]) + 1, *map(float, t[1:7])))
    box = None
    rows = []
    with open(bed) as f:
        for line in f:
            s = line.strip()
            if s.startswith("#"):
                t = s[1:].split()
                if t and t[0] == "box":
                    box = [float(v) for v in t[1:7]]
                continue
            if not s:
                continue
            t = s.split()
            if len(t) == 4:
                rows.append((len(rows) + 1, *map(float, t)))
            else:
                rows.append((int(t[0]) + 1, *map(float, t[1:5])))
    if box is None:
        sys.stderr.write("no '# box ...' line in %s\n" % bed)
        return 2
    with open(out, "w") as f:
        f.write("dempack bed %s\n\n%d atoms\n1 atom types\n\n" % (bed, len(rows)))
        f.write("%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\nAtoms\n\n" % tuple(box))
        for (i, x, y, z, r) in rows:
            f.write("%d 1 %.17g %.17g %.17g %.17g %.17g\n" % (i, 2 * r, density, x, y, z))
        if velocities:
            f.write("\nVelocities\n\n")
            for row in velocities:
                f.write("%d %.17g %.17g %.17g %.17g %.17g %.17g\n" % row)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env bash
# Sensitivity of the Case 1a crater and β at 100 µs to the choices a careful modeller questions:
# the domain size (1.5× in r and z), outflow instead of absorbing sides, the
# background-gas density (×10, same temperature) and the mixed-cell closure. Each variant is a `didymos run case1a` with overrides; the figures
# are printed by `didymos compare` and collected in sensitivity.csv.
#
#   bash cases/studies/sensitivity.sh [CPPR] [OUT]      (defaults: 5, out/sensitivity)
set -euo pipefail
cppr=${1:-5}
out=${2:-out/sensitivity}
bin=${DIDYMOS:-target/release/didymos}
mkdir -p "$out"
run() {
    local name=$1
    shift
    "$bin" run case1a --cppr "$cppr" --end-time "100 us" --out "$out/$name" "$@" >"$out/$name.log" 2>&1
    "$bin" compare "$out/$name" >"$out/$name.compare.txt"
}
run reference
# Domain: 120 × 168 base cells of 0.254 cm instead of 80 × 112 (r ≤ 30.48 cm, 36.58 cm of
# target and 6.10 cm of gas), its block grid moved down as `--cppr` moves the standard one: by
# half a block of the level below the finest, 4 × 2.54 mm / 2^(L−1) (decision note 0017).
shift_cm=$(python3 -c "import math; L=round(math.log2($cppr/1.25)); print(4*0.254/2**(L-1))")
lo_z=$(python3 -c "print(-36.576 - $shift_cm)")
hi_z=$(python3 -c "print(6.096 - $shift_cm)")
run domain --set "mesh.lo=[\"0 cm\", \"$lo_z cm\"]" --set "mesh.hi=[\"30.48 cm\", \"$hi_z cm\"]" \
    --set 'mesh.cells=[120, 168]'
# Boundaries: the side and the bottom outflow (zero gradient: a flow out leaves freely) instead
# of absorbing (the target beyond at rest resists it); the top is outflow in both (decision
# notes 0018 and 0020).
run outflow --set 'boundaries.x_hi=outflow' --set 'boundaries.y_lo=outflow'
# Gas: 1 mbar instead of 100 µbar at 293.15 K (ten times the density, 1.64e-4 kg/m³).
run gas10 --set 'regions.0.density=1.64e-4 kg/m^3' --set 'regions.0.temperature=293.15 K'
# Mixed-cell closures other than the default (compressibility-weighted). Equal strain heats a
# target sliver without bound and stops on the collapsed time step (its log says where).
run equal-strain --set 'hydro.closure=equal_strain' || echo "equal-strain: failed, see $out/equal-strain.log"
run pressure-equilibrium --set 'hydro.closure=pressure_equilibrium'
python3 - "$out" <<'PY'
import csv, sys, os
out = sys.argv[1]
cols = ["crater_depth_robust[m]", "crater_diameter_robust[m]", "beta_boundary_flux[-]",
        "beta_cth_v90[-]", "beta_plane_crossing[-]"]
def at100(name):
    if not os.path.exists(os.path.join(out, name, "summary.json")):
        return None
    rows = list(csv.DictReader(open(os.path.join(out, name, "history.csv"))))
    for a, b in zip(rows, rows[1:]):
        ta, tb = float(a["time[s]"]), float(b["time[s]"])
        if ta <= 1e-4 <= tb:
            w = (1e-4 - ta) / (tb - ta) if tb > ta else 0.0
            return [float(a[c]) + w * (float(b[c]) - float(a[c])) for c in cols]
    raise SystemExit(f"{name}: no row at 100 us")
ref = at100("reference")
with open(os.path.join(out, "sensitivity.csv"), "w") as f:
    f.write("variant," + ",".join(cols) + "," + ",".join("change_" + c for c in cols) + "\n")
    for name in ["reference", "domain", "outflow", "gas10", "equal-strain", "pressure-equilibrium"]:
        v = at100(name)
        if v is None:
            print(f"{name:22s} did not finish (see its log)")
            continue
        ch = [(x - r) / r for x, r in zip(v, ref)]
        f.write(name + "," + ",".join(f"{x:.6e}" for x in v) + "," + ",".join(f"{c:+.4f}" for c in ch) + "\n")
        print(f"{name:22s} " + " ".join(f"{x:.4g}" for x in v) + "   changes " + " ".join(f"{100*c:+.2f}%" for c in ch))
PY

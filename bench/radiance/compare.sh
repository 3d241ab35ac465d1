#!/usr/bin/env bash
# Times exitance and Radiance side by side on cases/office/office_room.toml (the office's room
# without furniture) and compares what each reads on the workplane and at the sensors.
#
#   bench/radiance/compare.sh EXITANCE_BIN OUT_DIR [REFERENCE_DIR]
#
# Needs Radiance's oconv, rtrace, ies2rad and rcalc on PATH (and its lib folder, with
# source.cal and rayinit.cal, in RAYPATH). Radiance is not packaged for Debian 12; it builds
# from its sources with CMake (-DBUILD_HEADLESS=ON). REFERENCE_DIR is a converged exitance
# run of the same case (docs/PERFORMANCE.md says which): with it, both answers are compared
# against it. RTRACE_OPTS overrides the Radiance settings (default: -ab 5, all else default).
set -euo pipefail

exitance=$(realpath "$1")
out=$2
reference=${3:+$(realpath "$3")}
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
rtrace_opts=${RTRACE_OPTS:--ab 5}
for tool in oconv rtrace ies2rad rcalc; do
    command -v "$tool" >/dev/null || { echo "compare.sh: $tool is not on PATH" >&2; exit 2; }
done
mkdir -p "$out"
out=$(cd "$out" && pwd)
export RAYPATH="$out:${RAYPATH:-}"

# exitance at the case's defaults, timed first.
/usr/bin/time -f "%e %U" -o "$out/exitance.time" \
    "$exitance" solve "$root/cases/office/office_room.toml" --out "$out/exitance" >/dev/null 2>&1

# The downlight from the case's own IES file. ies2rad writes the multiplier as the only real
# argument of brightdata's `corr`, which source_corr() of the Radiance 6 sources applies only
# when there are two or more: the light would read a million times too dim. A second argument
# (unused by the point correction) makes it count.
cd "$out"
ies2rad -dm -t default -l "$out" -o downlight "$root/cases/office/downlight.ies"
sed -i 's/^1 \([0-9.e+-]*\)$/2 \1 1/' downlight.rad
cp "$here/office_room.rad" .
oconv office_room.rad >room.oct

# The same points: the workplane's, then the sensors', each facing up.
{
    tail -n +2 exitance/grid-workplane.csv | awk -F, '{print $1, $2, $3, 0, 0, 1}'
    tail -n +2 exitance/sensors.csv | awk -F, '{print $2, $3, $4, 0, 0, 1}'
} >points.txt
grid_points=$(($(wc -l <exitance/grid-workplane.csv) - 1))

# Irradiance (W/m^2 in Radiance's units, 179 lm/W) to illuminance.
# shellcheck disable=SC2086,SC2016  # rtrace_opts is a list of options; rcalc's $1 is its own
/usr/bin/time -f "%e %U" -o radiance.time rtrace -n 2 -h -I $rtrace_opts room.oct <points.txt |
    rcalc -e '$1=179*(.265*$1+.670*$2+.065*$3)' >radiance.txt

# One table: point, exitance's lux, Radiance's lux (and the reference's).
lux_of() { tail -n +2 "$1/grid-workplane.csv" | cut -d, -f4; tail -n +2 "$1/sensors.csv" | cut -d, -f5; }
lux_of exitance >exitance.txt
columns=(exitance.txt radiance.txt)
if [[ -n $reference ]]; then
    lux_of "$reference" >reference.txt
    columns+=(reference.txt)
fi
{
    echo "point,exitance_lux,radiance_lux${reference:+,reference_lux}"
    paste -d, "${columns[@]}" |
        awk -F, -v n="$grid_points" '{name = NR <= n ? "grid" NR : "S" (NR - n); print name "," $0}'
} >points.csv

read -r ex_wall ex_user <exitance.time
read -r rad_wall rad_user <radiance.time
echo "exitance  wall ${ex_wall} s, user ${ex_user} s"
echo "radiance  wall ${rad_wall} s, user ${rad_user} s (rtrace -n 2 ${rtrace_opts})"
awk -F, -v n="$grid_points" -v ref="${reference:+1}" -v ew="$ex_wall" -v rw="$rad_wall" '
    NR == 1 { next }
    {
        k = NR - 1
        if (k <= n) { se += $2; sr += $3; if (ref) sf += $4 }
        if (ref) {
            de = ($2 - $4) / $4; dr = ($3 - $4) / $4
            if (de < 0) de = -de; if (dr < 0) dr = -dr
            if (de > we) we = de; if (dr > wr) wr = dr
            if (k > n) printf "%s  exitance %+.3f %%  radiance %+.3f %%\n", $1, 100 * ($2 - $4) / $4, 100 * ($3 - $4) / $4
        }
    }
    END {
        printf "Eavg      exitance %.2f lx  radiance %.2f lx", se / n, sr / n
        if (ref) printf "  reference %.2f lx: %+.3f %% and %+.3f %%", sf / n, 100 * (se - sf) / sf, 100 * (sr - sf) / sf
        printf "\n"
        if (ref) printf "worst point  exitance %.3f %%  radiance %.3f %%\n", 100 * we, 100 * wr
        printf "radiance wall / exitance wall: %.1f\n", rw / ew
    }' points.csv

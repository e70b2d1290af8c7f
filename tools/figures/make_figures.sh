#!/usr/bin/env bash
# Regenerates the work-precision diagrams of app/README.md "Choosing an integrator":
# tools/figures/{eccentric_orbit,stiff_spring_chain}.{csv,png}.
#
# Each scene gets one reference trajectory (dop853 at rtol = atol = 1e-14,
# written by `physim run`) shared by two studies: the error-controlled methods
# across tolerances, and the fixed-step methods across steps. Wall times are
# medians of 5 repeats on one thread; they depend on the machine, evaluation
# counts and errors do not. PHYSIM_BIN=path skips the build and uses that binary.
set -euo pipefail
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
out="$repo/tools/figures"
physim="${PHYSIM_BIN:-$repo/build/app/physim}"
python="$repo/.venv/bin/python"
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

[[ -n "${PHYSIM_BIN:-}" ]] || "$repo/tools/build.sh"

# study SCENE ADAPTIVE_METHODS TOLERANCES FIXED_METHODS DTS GUIDES
study() {
  local scene="$1" adaptive="$2" tolerances="$3" fixed="$4" dts="$5" guides="$6"
  local name
  name="$(basename "$scene" .yaml)"
  # In the work directory, so the table names the reference "NAME.h5".
  cd "$work"
  "$physim" run "$repo/scenes/$scene" -o "$name.h5" --quiet \
    --set solver.integrator=dop853 --set solver.rtol=1e-14 --set solver.atol=1e-14
  "$physim" study "$repo/scenes/$scene" --reference "$name.h5" --repeats 5 --quiet \
    --integrators "$adaptive" --tolerances "$tolerances" --csv adaptive.csv
  "$physim" study "$repo/scenes/$scene" --reference "$name.h5" --repeats 5 --quiet \
    --integrators "$fixed" --dts "$dts" --csv fixed.csv
  # One table: the adaptive rows, then the fixed rows without a second header.
  { cat adaptive.csv; tail -n +2 fixed.csv; } > "$out/$name.csv"
  "$python" "$repo/tools/plot_study.py" "$out/$name.csv" -o "$out/$name.png" --guides "$guides"
}

study eccentric_orbit.yaml rk4+doubling,heun_euler,bs32,dopri5,dop853 1e-3:1e-12:10 \
  verlet,rk4 1e-2:1.5625e-4:7 2,4,8
study stiff_spring_chain.yaml heun_euler,bs32,dopri5,dop853 1e-2:1e-10:9 \
  verlet,rk4,implicit_euler 1e-2:7.8125e-5:8 1,4

# Sourced by tools/test.sh and tools/sanitize.sh: CPU seconds (user + system)
# of the child processes that ended since the last call, for the phase lines.
# `times` must run in the calling shell itself: in a pipeline or $(...) it
# would run in a fork, whose children's times start again at zero. A
# background subshell (sanitize.sh's fuzzing) counts its own children from 0.
cpu_dir="$(mktemp -d)"
trap 'rm -rf "$cpu_dir"' EXIT
cpu_total=0
# Sets cpu_phase to the CPU seconds since the previous call in this shell.
cpu_since() {
  local file="$cpu_dir/$BASHPID" now
  times >"$file"
  now=$(awk 'NR == 2 { split($1, u, "m"); split($2, s, "m"); printf "%.0f", u[1] * 60 + u[2] + s[1] * 60 + s[2] }' "$file")
  cpu_phase=$((now - cpu_total))
  cpu_total=$now
}

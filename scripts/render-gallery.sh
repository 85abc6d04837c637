#!/usr/bin/env bash
# Runs every example scene (examples/*/scene.toml) and renders its examples/NAME/picture.png with
# paraview/render.py in headless ParaView (each under xvfb-run when there is no X display).
#
#   scripts/render-gallery.sh            all examples
#   scripts/render-gallery.sh NAME...    only these
#
# An example folder may hold gallery.args with the options for both steps, e.g.
#   run: --duration 0.2
#   render: --array strain --time 6e-4 --view iso
# (run: goes to `fiberdem run`, render: to render.py; without the file the scene runs for its
# full duration and is rendered with the defaults). `picture: plot` instead draws the picture
# with the example's own `check.py OUT --plot picture.png` (a curve, not a view). Runs go to out/gallery/NAME (or
# $GALLERY_OUT/NAME). Needs build/fiberdem (scripts/build.sh) and ParaView (install-deps.sh).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)

if ! command -v pvbatch >/dev/null; then
  echo "render-gallery: pvbatch not found (scripts/install-deps.sh installs paraview)" >&2
  exit 1
fi
xvfb=()
if [ -z "${DISPLAY:-}" ]; then
  if ! command -v xvfb-run >/dev/null; then
    echo "render-gallery: no X display and no xvfb-run (scripts/install-deps.sh installs xvfb)" >&2
    exit 1
  fi
  xvfb=(xvfb-run -a)
fi

# pvbatch on a fresh X server; tried up to three times, as a busy machine now and then loses
# the connection to Xvfb ("bad X server connection").
render() {
  local log=$1 attempt
  shift
  for attempt in 1 2 3; do
    if "${xvfb[@]}" pvbatch "$root/paraview/render.py" "$@" >>"$log" 2>&1; then return 0; fi
    grep -q "bad X server connection" "$log" || return 1
    echo "render-gallery: X connection lost (attempt $attempt), retrying" >>"$log"
  done
  return 1
}
exe=$root/build/fiberdem
[ -x "$exe" ] || { echo "render-gallery: $exe not found: run scripts/build.sh" >&2; exit 1; }
out=${GALLERY_OUT:-$root/out/gallery}

names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for scene in "$root"/examples/*/scene.toml; do names+=("$(basename "$(dirname "$scene")")"); done
fi

# One line of options from gallery.args: the text after "KEY:" (empty if absent).
options() {
  local file=$1 key=$2
  [ -f "$file" ] || return 0
  sed -n "s/^[[:space:]]*$key:[[:space:]]*//p" "$file" | head -n 1
}

seconds() { awk -v a="$1" -v b="$2" 'BEGIN { printf "%.1f", b - a }'; }

failed=0
printf '%-22s %8s %8s %9s  %s\n' example run_s render_s kB result
for name in "${names[@]}"; do
  dir=$root/examples/$name
  if [ ! -f "$dir/scene.toml" ]; then
    echo "render-gallery: $dir/scene.toml not found" >&2
    failed=1
    continue
  fi
  read -r -a run_args <<<"$(options "$dir/gallery.args" run)"
  read -r -a render_args <<<"$(options "$dir/gallery.args" render)"
  log=$out/$name.log
  mkdir -p "$out"
  t0=$(date +%s.%N)
  if ! "$exe" run "$dir/scene.toml" --out "$out/$name" --overwrite -q "${run_args[@]}" >"$log" 2>&1; then
    printf '%-22s %8s %8s %9s  %s\n' "$name" - - - "run failed: see $log"
    failed=1
    continue
  fi
  t1=$(date +%s.%N)
  if [ "$(options "$dir/gallery.args" picture)" = plot ]; then
    if ! /usr/bin/python3 "$dir/check.py" "$out/$name" --plot "$dir/picture.png" >>"$log" 2>&1; then
      printf '%-22s %8s %8s %9s  %s\n' "$name" - - - "plot failed: see $log"
      failed=1
    fi
    continue
  fi
  if ! render "$log" "$out/$name" --out "$dir/picture.png" "${render_args[@]}"; then
    printf '%-22s %8s %8s %9s  %s\n' "$name" - - - "render failed: see $log"
    failed=1
    continue
  fi
  t2=$(date +%s.%N)
  kb=$(( $(stat -c %s "$dir/picture.png") / 1024 ))
  printf '%-22s %8.1f %8.1f %9d  %s\n' "$name" "$(seconds "$t0" "$t1")" "$(seconds "$t1" "$t2")" \
    "$kb" "$(grep '^render.py:' "$log" | tail -n 1 | sed 's/^render.py: [^:]*: //')"
done
exit $failed

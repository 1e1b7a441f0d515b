#!/bin/bash
# The README's demo, `experiment global`, `compare` and `scen` commands run by two builds of the CLI,
# their outputs diffed with the wall-clock timings masked (scripts/norm_outputs.py).
#
#   scripts/same_outputs.sh run REV BIN OUT   # BIN (the release CLI built at REV) on REV's data files
#   scripts/same_outputs.sh diff OUT_A OUT_B  # one line per output: same / DIFFERENT
#
# Build BIN with `git checkout REV && cargo build --release -p fusionnav-cli` (or in a worktree).
set -u
here=$(cd "$(dirname "$0")" && pwd)
case ${1:-} in
run)
  rev=$2; bin=$(realpath "$3"); out=$(realpath -m "$4"); data=$out/data
  mkdir -p "$out"; rm -rf "$data"; mkdir "$data"
  git -C "$here/.." archive "$rev" experiments crates | tar -x -C "$data"
  cd "$data"
  m=crates/fusionnav/tests/data/movingai; w=experiments/weights/train.toml
  run() { local name=$1; shift; "$bin" "$@" > "$out/$name" 2> "$out/$name.err"; echo "$name rc=$?" >> "$out/rc.txt"; }
  run demo.txt demo --out "$out/demo-files"
  run eg.txt experiment global
  run eg.json experiment global --json
  run eg-room.txt experiment global --scen $m/room-32-32-4-random-1.scen
  run eg-room.json experiment global --scen $m/room-32-32-4-random-1.scen --json
  run cmp-paper.txt compare --scenarios experiments/scenarios/paper-static.toml experiments/scenarios/paper-dynamic.toml --weights $w
  run cmp-paper.json compare --scenarios experiments/scenarios/paper-static.toml experiments/scenarios/paper-dynamic.toml --weights $w --json
  run cmp-heldout-paper.txt compare --scenarios experiments/heldout --weights $w --profile paper
  run cmp-heldout-paper.json compare --scenarios experiments/heldout --weights $w --profile paper --json
  run cmp-heldout-robust.txt compare --scenarios experiments/heldout --weights $w
  run scen-brc.txt scen $m/brc202d.map.scen
  run scen-den-improved.txt scen $m/den312d.map.scen --planner improved
  run scen-den-compare.txt scen $m/den312d.map.scen --compare
  rm -rf "$data";;
diff)
  a=$(realpath "$2"); b=$(realpath "$3")
  norm() { python3 "$here/norm_outputs.py" "$1" | sed "s|$2|OUT|g"; }
  for f in $(cd "$a" && ls *.txt *.json *.err demo-files/* | grep -v '^rc.txt$'); do
    if [ ! -e "$b/$f" ]; then echo "MISSING   $f"; continue; fi
    case $f in
      *.png) cmp -s "$a/$f" "$b/$f" && s=same || s=DIFFERENT;;
      *) [ -z "$(diff <(norm "$a/$f" "$a") <(norm "$b/$f" "$b"))" ] && s=same || s=DIFFERENT;;
    esac
    printf '%-9s %s\n' $s "$f"
  done;;
*) sed -n 2,8p "$0"; exit 2;;
esac

#!/bin/sh
# `make demo`: the closed loop on the built-in default scene (6 ODE robots
# swapping across a 2.5 m ring, driven by the timed accelerator), then the
# thesis' test tables through the golden model. Usage: demo.sh MRCA [OUT_DIR]
set -eu
mrca=$1
out=${2:-out/demo}
here=$(dirname "$0")

echo "== mrca run --out $out   (built-in default scene, policy rvo, thesis-parallel architecture)"
"$mrca" run --out "$out"
echo
echo "summary: $out/summary.json"
if [ -f "$out/trajectories.png" ]; then
    echo "plot:    $out/trajectories.png"
else
    echo "plot:    (not drawn: see the note above)"
fi
echo "trace:   $out/trace.json (open in https://ui.perfetto.dev)"
echo

echo "== the thesis' Tables 4.1-4.5 through the golden model (mrca eval --policy thesis)"
for block in um cd; do
    got=$("$mrca" eval "$block" --policy thesis < "$here/vectors/thesis_$block.jsonl")
    want=$(cat "$here/vectors/thesis_$block.expected.jsonl")
    if [ "$got" = "$want" ]; then
        echo "  $block: $(echo "$got" | wc -l) vectors, every output as in the thesis"
    else
        echo "  $block: MISMATCH"
        echo "  got:      $got"
        echo "  expected: $want"
        exit 1
    fi
done

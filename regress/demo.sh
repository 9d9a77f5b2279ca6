#!/bin/sh
# `make demo` until the closed loop exists: the thesis' test tables through
# `mrca eval`, printed beside the values the thesis expects.
set -eu
mrca=$1
here=$(dirname "$0")
show() {
    block=$1; shift
    echo "== mrca eval $block $* < regress/vectors/thesis_$block.jsonl"
    "$mrca" eval "$block" "$@" < "$here/vectors/thesis_$block.jsonl"
    echo "-- expected (thesis tables):"
    cat "$here/vectors/thesis_$block.expected.jsonl"
}
show um --policy thesis
show cd --policy thesis
echo
echo "The closed-loop demo (ODE robots driven by the accelerator) is not built yet;"
echo "these are the thesis' Table 4.1-4.5 vectors through the golden model."

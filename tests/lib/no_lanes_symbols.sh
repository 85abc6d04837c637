#!/bin/sh
# Usage: no_lanes_symbols.sh NM LIBRARY
# Passes when nm lists LIBRARY's symbols and none is an out-of-line function that names LanesOf
# (tests/lib/CMakeLists.txt, lanes_all_inlined). A failing nm or an empty listing fails too:
# "no such symbol" must not be what an unreadable file gives.
set -u
listing=$("$1" -C "$2") || { echo "nm failed on $2"; exit 1; }
[ -n "$listing" ] || { echo "nm listed no symbols of $2"; exit 1; }
if printf '%s\n' "$listing" | grep -E ' [TtWw] .*LanesOf<'; then
    echo "out-of-line LanesOf code in $2 (above)"
    exit 1
fi
echo "no out-of-line LanesOf code among $(printf '%s\n' "$listing" | wc -l) symbols of $2"

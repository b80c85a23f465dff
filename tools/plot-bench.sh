#!/usr/bin/env bash
# Draws every DIR/*.dat that `linea bench` wrote as DIR/NAME.png with gnuplot: column 1 against
# each other column, titled from the header lines (# title, # xlabel:, # ylabel:, # log:) and
# the column names. Usage: tools/plot-bench.sh bench-results/plots
set -euo pipefail
dir="${1:?usage: plot-bench.sh DIR}"
command -v gnuplot >/dev/null || { echo "plot-bench: gnuplot is not installed (apt-get install gnuplot-nox)" >&2; exit 1; }
for dat in "$dir"/*.dat; do
  [ -e "$dat" ] || continue
  png="${dat%.dat}.png"
  title=$(sed -n '1s/^# //p' "$dat")
  xlabel=$(sed -n 's/^# xlabel: //p' "$dat")
  ylabel=$(sed -n 's/^# ylabel: //p' "$dat")
  log=$(sed -n 's/^# log: //p' "$dat")
  columns=$(grep -v '^#' "$dat" | head -1 | wc -w)
  logset=""
  [[ "$log" == *x* ]] && logset+="set logscale x; "
  [[ "$log" == *y* ]] && logset+="set logscale y; "
  gnuplot <<GP
set terminal pngcairo size 900,560 font "sans,10"
set output "$png"
set title "$title" noenhanced
set xlabel "$xlabel" noenhanced
set ylabel "$ylabel" noenhanced
set key outside right top noenhanced
set grid
$logset
set datafile commentschars "#"
plot for [c=2:$columns] "$dat" using 1:c with linespoints pointsize 0.7 title columnheader(c)
GP
done

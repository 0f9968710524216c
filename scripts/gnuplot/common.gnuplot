# Shared settings for every plot: PNG, CSV input with a header row.
set terminal pngcairo size 1100,760 noenhanced font ",10"
set output out
set datafile separator ","
set key autotitle columnhead
set grid

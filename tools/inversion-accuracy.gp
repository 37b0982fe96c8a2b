# Interval accuracy against time for the inversion methods (docs/inversion.md). Driven by
# tools/inversion-accuracy.sh, which sets: csv (input table), png (output), machine (title text).
if (!exists("csv")) csv = "docs/figures/inversion-accuracy.csv"
if (!exists("png")) png = "docs/figures/inversion-accuracy.png"
if (!exists("machine")) machine = ""

set terminal pngcairo size 1000,700 enhanced font "DejaVu Sans,11"
set output png
set datafile separator ","
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set yrange [1e-11:3]
set xlabel "wall time per inversion [s, one core]"
set ylabel "error of the 95 % bounds vs converged grid [deg] (mcmc: RMS over 8 seeds)"
set title "Friction angle from one depth, Phobos (g 0.0057 m/s^2, 0.1 m/s +/- 5 %), sphere 1 kg, 10 cm".(machine eq "" ? "" : "\n".machine)
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set xrange [1e-4:10]
set key bottom right box opaque

sel(m, c) = (strcol(1) eq m && strcol(2) eq c)
plot csv using (sel("grid", "sigma_z_1mm") ? $4 : 1/0):5 with linespoints pt 5 lw 2 lc rgb "#1f77b4" title "grid, panels 1 ... 128, {/Symbol s}_z 1 mm", \
     csv using (sel("grid", "sigma_z_5mm") ? $4 : 1/0):5 with linespoints pt 4 lw 2 dt 2 lc rgb "#1f77b4" title "grid, {/Symbol s}_z 5 mm", \
     csv using (sel("mcmc", "sigma_z_1mm") ? $4 : 1/0):5 with linespoints pt 7 lw 2 lc rgb "#d62728" title "mcmc, 125 ... 16000 steps x 32 walkers, {/Symbol s}_z 1 mm", \
     csv using (sel("mcmc", "sigma_z_5mm") ? $4 : 1/0):5 with linespoints pt 6 lw 2 dt 2 lc rgb "#d62728" title "mcmc, {/Symbol s}_z 5 mm", \
     csv using (sel("lsq", "sigma_z_1mm") ? $4 : 1/0):5 with points pt 9 ps 2 lc rgb "#2ca02c" title "lsq (Laplace), {/Symbol s}_z 1 mm (near-Gaussian)", \
     csv using (sel("lsq", "sigma_z_5mm") ? $4 : 1/0):5 with points pt 8 ps 2 lc rgb "#2ca02c" title "lsq, {/Symbol s}_z 5 mm (skewed: flagged gaussian\\_band\\_unreliable)"

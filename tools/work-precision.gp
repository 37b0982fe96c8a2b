# Work-precision chart of the Eq. 12 depth (docs/performance.md). Driven by
# tools/work-precision.sh, which sets: csv (input table), png (output), machine (title text).
if (!exists("csv")) csv = "docs/figures/work-precision.csv"
if (!exists("png")) png = "docs/figures/work-precision.png"
if (!exists("machine")) machine = ""

set terminal pngcairo size 1000,700 enhanced font "DejaVu Sans,11"
set output png
set datafile separator ","
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set xrange [0.02:100]
set yrange [1e-17:1]
set xlabel "CPU time per case [{/Symbol m}s, one core]"
set ylabel "relative depth error (mean over Fr 0.5, 1, 3, 10)"
set title "Eq. 12 depth, paper fit (F = 4.07, H = 1.66, Z_1 = 0.4)".(machine eq "" ? "" : "\n".machine)
set grid xtics ytics mxtics mytics lc rgb "#dddddd"
set key bottom right box opaque
set arrow from graph 0, first 1.11e-16 to graph 1, first 1.11e-16 nohead dt 3 lc rgb "#888888"
set label "eps/2" at graph 0.01, first 2.2e-16 tc rgb "#666666"

is(m) = (strcol(1) eq m)
# The closed form equals the rounded 50-digit root (error 0): drawn at eps/2, its bound.
closed_err(e) = (e > 1.11e-16 ? e : 1.11e-16)

plot csv using (is("closed_form") ? $4 : 1/0):(closed_err($7)) \
       with points pt 7 ps 2.2 lc rgb "#000000" title "closed form (vs 50-digit root)", \
     csv using (is("ours_dopri5") ? $4 : 1/0):5 \
       with linespoints pt 5 ps 1.2 lw 2 lc rgb "#1f77b4" title "ours: integrate::trajectory, rtol 1e-4 (left) ... 1e-12 (right)", \
     csv using (is("plain_dopri5") ? $4 : 1/0):5 \
       with linespoints pt 4 ps 1.2 lw 1.5 dt 2 lc rgb "#2ca02c" title "plain Odeint dopri5 + toms748, same rtol (kink in RHS)", \
     csv using (is("rk4_fixed") ? $4 : 1/0):5 \
       with linespoints pt 9 ps 1.2 lw 1.5 lc rgb "#d62728" title "fixed-step RK4, dt = 1/8 (left) ... 1/4096 (right)"

# Convergence in the step of the Monte Carlo's first passage (docs/path-integration.md section 6.6): |error| against
# the step (marked interval / n, n = 2, 4, 8, 16) on common Brownian paths, 40,000 samples, errors against n = 32.
# Data: convergence_orders.dat, the lines printed by
#   DRILLSIM_PRINT_ORDERS=1 build/bin/drillsim_tests "long: MC stick mass t1..t13*"
# (law crossings "quantity" n error se fitted_order). Made with: gnuplot docs/figures/convergence_orders.gp
# (run from the repository root), writing docs/figures/convergence_orders.png.
set terminal pngcairo size 1100,480 font ",10"
set output "docs/figures/convergence_orders.png"
data = "docs/figures/convergence_orders.dat"
set multiplot layout 1,2
set logscale xy
set format y "10^{%L}"
set xlabel "step / marked interval (1/n)"
set ylabel "|error| against n = 32"
set key bottom right
set grid
set xrange [0.05:0.6]
# A step fraction of the marked interval; error bars are the paired standard errors.
h(n) = 1.0 / n
set title "stick mass at t13"
plot data using (strcol(1) eq "coulomb" && strcol(2) eq "on" && strcol(3) eq "stick mass t13" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "Coulomb, crossings on", \
     data using (strcol(1) eq "coulomb" && strcol(2) eq "off" && strcol(3) eq "stick mass t13" ? h($4) : NaN):(abs($5)):6 with yerrorlines dt 2 title "Coulomb, crossings off", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "on" && strcol(3) eq "stick mass t13" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "exponential, crossings on", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "off" && strcol(3) eq "stick mass t13" ? h($4) : NaN):(abs($5)):6 with yerrorlines dt 2 title "exponential, crossings off", \
     0.02 * x title "slope 1" lc rgb "gray", 0.01 * sqrt(x) title "slope 1/2" lc rgb "gray" dt 3
set title "slip duration (s), crossings on; dashed: off"
set ylabel "|error| against n = 32 (s)"
plot data using (strcol(1) eq "exponential" && strcol(2) eq "on" && strcol(3) eq "slip p10" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "exponential p10", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "on" && strcol(3) eq "slip p50" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "exponential p50", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "on" && strcol(3) eq "slip p90" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "exponential p90", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "on" && strcol(3) eq "slip mean" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "exponential mean", \
     data using (strcol(1) eq "exponential" && strcol(2) eq "off" && strcol(3) eq "slip mean" ? h($4) : NaN):(abs($5)):6 with yerrorlines dt 2 title "exponential mean, off", \
     data using (strcol(1) eq "coulomb" && strcol(2) eq "on" && strcol(3) eq "slip mean" ? h($4) : NaN):(abs($5)):6 with yerrorlines lw 2 title "Coulomb mean", \
     data using (strcol(1) eq "coulomb" && strcol(2) eq "off" && strcol(3) eq "slip mean" ? h($4) : NaN):(abs($5)):6 with yerrorlines dt 2 title "Coulomb mean, off", \
     0.008 * x title "slope 1" lc rgb "gray", 0.002 * sqrt(x) title "slope 1/2" lc rgb "gray" dt 3
unset multiplot

# doc/cycle-adaptive.gp - slip and wheel-cylinder pressure of the front-left
# wheel through ABS cycles on the dry straight stop, fixed against adaptive:
#   ./absim run straight-mu09-abs --quiet --dt-out 0.005 --csv fixed.csv
#   ./absim run straight-mu09-adaptive --quiet --dt-out 0.005 --csv adaptive.csv
#   gnuplot doc/cycle-adaptive.gp      (writes doc/cycle-adaptive.png)
fixed = exists("fixed") ? fixed : "fixed.csv"
adaptive = exists("adaptive") ? adaptive : "adaptive.csv"
set terminal pngcairo size 900,650
set output "doc/cycle-adaptive.png"
set datafile separator ","
set key autotitle columnhead
set multiplot layout 2,1 title "Dry straight stop (mu 0.9, 50 kgf), front-left wheel"
set xrange [2.9:3.5]
set grid
set ylabel "slip"
set yrange [0:0.3]
plot fixed using "t_s":"slip_fl" with lines lw 2 title "fixed (decel ratio 0.78)", \
     adaptive using "t_s":"slip_fl" with lines lw 2 title "adaptive + EBD (0.99)", \
     adaptive using "t_s":"slip_thr_front" with lines dt 2 lc rgb "gray40" title "adaptive lam1_f"
set ylabel "p_fl (MPa)"
set xlabel "t (s)"
set yrange [0:10]
plot fixed using "t_s":(column("p_fl_Pa")/1e6) with lines lw 2 title "fixed", \
     adaptive using "t_s":(column("p_fl_Pa")/1e6) with lines lw 2 title "adaptive + EBD"
unset multiplot

set terminal pngcairo size 1100,750 enhanced font 'Sans,11'
set output 'pareto.png'
set datafile separator ','
set logscale xy
set grid
set key outside right
set xlabel 'wall time [s] (mesh, model and solve, from scratch)'
set ylabel 'relative L2 error of u against the fine FE reference'
set title 'B1 plate with a hole: speed against error'
plot 'curve_0.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=3 none', \
     'curve_1.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=3 none', \
     'curve_2.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=3 energy', \
     'curve_3.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=3 energy', \
     'curve_4.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=3 tensor', \
     'curve_5.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=3 tensor', \
     'curve_6.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=5 none', \
     'curve_7.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=5 none', \
     'curve_8.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=5 energy', \
     'curve_9.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=5 energy', \
     'curve_10.csv' skip 1 using 4:6 with linespoints title 'PD adr, m=5 tensor', \
     'curve_11.csv' skip 1 using 4:6 with linespoints title 'PD implicit, m=5 tensor', \
     'curve_12.csv' skip 1 using 4:6 with linespoints title 'FE, Q1', \
     'curve_13.csv' skip 1 using 4:6 with linespoints title 'FE, Q2', \
     'curve_14.csv' skip 1 using 4:6 with linespoints title 'hybrid implicit, PD r<=0.010 Q1', \
     'curve_15.csv' skip 1 using 4:6 with linespoints title 'hybrid adr, PD r<=0.010 Q1', \
     'curve_16.csv' skip 1 using 4:6 with linespoints title 'hybrid implicit, PD r<=0.0075 Q1', \
     'curve_17.csv' skip 1 using 4:6 with linespoints title 'hybrid adr, PD r<=0.0075 Q1'

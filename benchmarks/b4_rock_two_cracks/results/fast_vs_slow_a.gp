set terminal pngcairo size 900,600 enhanced font 'Sans,11'
set output 'figures_fast_vs_slow_model_a.png'
set datafile separator ','
set title 'B4 model A: macroscopic stress-strain, fast (1e-6 mm/iteration) and slow (1e-7 mm/iteration)'
set xlabel 'strain 2 Delta / L [-]'
set ylabel 'stress [Pa]'
set grid
plot 'model_a_fast/load_steps.csv' skip 1 using 7:8 with lines title 'fast', 'model_a_slow/load_steps.csv' skip 1 using 7:8 with lines title 'slow'

# The scaling plot of benchmark/README.md, from scaling.csv (qmp_bench --format csv).
#   apt-get install -y gnuplot-nox   (Debian; any gnuplot >= 5.2)
#   cd benchmark && gnuplot plot_scaling.gp        -> scaling.svg
set terminal svg size 1500,480 dynamic font "sans,12" background "white"
set output "scaling.svg"
set datafile separator ","
set key top left font ",10" spacing 1.1
set logscale xy
set format x "10^{%L}"
set format y "10^{%L}"
set grid xtics ytics mxtics mytics lc rgb "#dddddd"

rock(c) = (strstrt(strcol("mesh"), "rockerarm") > 0) ? column(c) : 1/0
brack(c) = (strstrt(strcol("mesh"), "bracket") > 0) ? column(c) : 1/0

set multiplot layout 1,3 title "qmp scaling: rockerarm (23,846 quads) and the built-in bracket (1,312 quads), refined 4x per level; medians"

set title "time per stage against quads (rockerarm: lines, bracket: points)"
set xlabel "quads F"
set ylabel "ms"
plot "scaling.csv" using "faces":(rock("read_ms")) with linespoints lw 2 pt 7 title "read (parse + soup check + Surface\\_mesh)", \
     "" using "faces":(rock("validate_ms")) with linespoints lw 2 pt 7 title "setup (validate + topology)", \
     "" using "faces":(rock("dihedral_ms")) with linespoints lw 2 pt 7 title "dihedral angles", \
     "" using "faces":(rock("mcg_trace_ms")) with linespoints lw 2 pt 7 title "MCG trace", \
     "" using "faces":(rock("mcg_cut_ms")) with linespoints lw 2 pt 7 title "MCG cut", \
     "" using "faces":(rock("sc_trace_ms")) with linespoints lw 2 pt 7 title "SC trace", \
     "" using "faces":(rock("pf_flip_ms")) with linespoints lw 2 pt 7 title "PF", \
     "" using "faces":(rock("mcg_check_ms")) with linespoints lw 2 pt 7 title "check", \
     "" using "faces":(brack("read_ms")) with points pt 6 lc 1 notitle, \
     "" using "faces":(brack("validate_ms")) with points pt 6 lc 2 notitle, \
     "" using "faces":(brack("dihedral_ms")) with points pt 6 lc 3 notitle, \
     "" using "faces":(brack("mcg_trace_ms")) with points pt 6 lc 4 notitle, \
     "" using "faces":(brack("mcg_cut_ms")) with points pt 6 lc 5 notitle, \
     "" using "faces":(brack("sc_trace_ms")) with points pt 6 lc 6 notitle, \
     "" using "faces":(brack("pf_flip_ms")) with points pt 6 lc 7 notitle, \
     "" using "faces":(brack("mcg_check_ms")) with points pt 6 lc 8 notitle

set title "MCG tracing against traced edges"
set xlabel "edges traced by the MCG, E_t"
set ylabel "ms"
plot "scaling.csv" using "traced_edges":(rock("mcg_trace_ms")) with linespoints lw 2 pt 7 lc 4 title "MCG trace, rockerarm", \
     "" using "traced_edges":(brack("mcg_trace_ms")) with linespoints lw 2 pt 6 lc 4 dt 2 title "MCG trace, bracket", \
     "" using "traced_edges":(rock("walk_cold_ms")) with linespoints lw 2 pt 7 lc 2 title "raw walk, cold caches, rockerarm", \
     "" using "traced_edges":(brack("walk_cold_ms")) with linespoints lw 2 pt 6 lc 2 dt 2 title "raw walk, cold caches, bracket", \
     "" using "traced_edges":(rock("walk_ms")) with linespoints lw 2 pt 7 lc 3 title "raw walk, warm, rockerarm", \
     "" using "traced_edges":(brack("walk_ms")) with linespoints lw 2 pt 6 lc 3 dt 2 title "raw walk, warm, bracket", \
     "" using "traced_edges":(rock("dihedral_ms")) with linespoints lw 1 pt 7 lc 8 title "dihedral angles (all edges), rockerarm"

set title "peak memory against quads"
set xlabel "quads F"
set ylabel "MB"
plot "scaling.csv" using "faces":(rock("pipeline_peak_rss_mb")) with linespoints lw 2 pt 7 lc 1 title "peak RSS, pipeline (mesh included), rockerarm", \
     "" using "faces":(rock("peak_rss_mb")) with linespoints lw 2 pt 7 lc 7 title "peak RSS, with reading, rockerarm", \
     "" using "faces":(rock("mesh_mb")) with linespoints lw 2 pt 7 lc 3 title "loaded Surface\\_mesh, rockerarm", \
     "" using "faces":(brack("pipeline_peak_rss_mb")) with linespoints lw 2 pt 6 lc 1 dt 2 title "peak RSS, pipeline, bracket", \
     "" using "faces":(brack("mesh_mb")) with linespoints lw 2 pt 6 lc 3 dt 2 title "loaded Surface\\_mesh, bracket"
unset multiplot

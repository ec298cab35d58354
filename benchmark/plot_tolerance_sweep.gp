# The plot of the layouts by tolerance in benchmark/README.md and doc/bspline.md, from
# tolerance_sweep.csv (qmp_bench --sweep tolerance --format csv).
#   apt-get install -y gnuplot-nox   (Debian; any gnuplot >= 5.2)
#   cd benchmark && gnuplot plot_tolerance_sweep.gp        -> tolerance_sweep.svg
# One panel per mesh (up to 12, in the order of the CSV): x, the tolerance T / bounding-box
# diagonal; y, the patches of the layout by tolerance (qmp fit --tolerance T), filled where its
# max deviation is within T, open where T is below what the paper's layout reaches (the tool
# refuses); the red diamond is the default layout (the paper's method): its patches at the max
# deviation of its own watertight fit.
set terminal svg size 1500,1000 dynamic font "sans,12" background "white"
set output "tolerance_sweep.svg"
set datafile separator ","
set grid xtics ytics lc rgb "#dddddd"
unset key  # the title says what the marks are

# the meshes of the CSV, in its order (their names hold no spaces or commas)
meshes = system("awk -F, 'NR > 1 && $2 == \"\\\"default\\\"\" { gsub(/\"/, \"\", $1); print $1 }' tolerance_sweep.csv")

is(kind) = strcol("row") eq kind
this(name) = strcol("mesh") eq name

set logscale x
set xrange [0.07:3]
set xtics ("0.1" 0.1, "0.2" 0.2, "0.5" 0.5, "1" 1, "2" 2)
set format y "%g"

set multiplot layout 3,4 margins 0.05,0.98,0.06,0.89 spacing 0.05,0.1 title \
  "Layouts by tolerance: patches against T (qmp_bench --sweep tolerance)\n" . \
  "blue: qmp fit --tolerance T, within T;  open grey: T below the paper's own max deviation (the tool refuses);  " . \
  "red diamond: the default layout, at the max deviation of its watertight fit" noenhanced
do for [i = 1:words(meshes)] {
  name = word(meshes, i)
  set title name noenhanced
  # the mesh's patch counts, with a margin (also when every T gives the same count)
  set autoscale y   # stats of one column keeps to the y range of the panel before
  stats [*:*] "tolerance_sweep.csv" using (this(name) ? column("patches") : 1/0) nooutput name "P"
  margin = (P_max - P_min) / 8. > 2 ? (P_max - P_min) / 8. : 2
  set yrange [P_min - margin:P_max + margin]
  set ytics ceil((P_max - P_min + 2 * margin) / 6)  # whole patches
  set xlabel (i > 8 ? "T, % of the bounding-box diagonal" : "")
  set ylabel ((i - 1) % 4 == 0 ? "patches" : "")
  plot "tolerance_sweep.csv" \
         using (this(name) && is("tolerance") ? 100 * column("tolerance_relative") : 1/0):"patches" \
         smooth unique with lines lc rgb "#9ecae1" lw 1.5 notitle, \
       "" using (this(name) && is("tolerance") && column("within_tolerance") == 1 ? 100 * column("tolerance_relative") : 1/0):"patches" \
         with points pt 7 ps 0.9 lc rgb "#3182bd" notitle, \
       "" using (this(name) && is("tolerance") && column("within_tolerance") == 0 ? 100 * column("tolerance_relative") : 1/0):"patches" \
         with points pt 6 ps 0.9 lc rgb "#636363" notitle, \
       "" using (this(name) && is("default") ? 100 * column("default_max_deviation_relative") : 1/0):"patches_default" \
         with points pt 13 ps 1.6 lc rgb "#de2d26" notitle
}
unset multiplot

# The sweep plots of benchmark/README.md, from sweep.csv (qmp_bench --sweep --format csv).
#   apt-get install -y gnuplot-nox   (Debian; any gnuplot >= 5.2)
#   cd benchmark && gnuplot plot_sweep.gp        -> sweep.svg
# x: patches against the setting "tau 15" (the paper's reading, the default of earlier versions) on
# the same mesh; left, y: feature coverage minus the straight-chain bound (>= 0: the bound reached);
# right, y: rms deviation of the paper's fitting against that of "tau 15". One point per mesh and
# setting; method mcg (no feature curves) for the paper's Fig. 13 claim.
set terminal svg size 1500,560 dynamic font "sans,12" background "white"
set output "sweep.svg"
set datafile separator ","
set key inside left bottom font ",10" spacing 1.1 box opaque
set grid xtics ytics lc rgb "#dddddd"

is(label) = strcol("setting") eq label
has(text) = strstrt(strcol("setting"), text) > 0

set multiplot layout 1,2 title "fc over its parameters on the paper and CAD meshes of ../shared/meshes (one point per mesh and setting)"

set title "feature coverage against patches"
set xlabel "patches / patches of 'tau 15'"
set ylabel "coverage - straight-chain bound"
set arrow 1 from graph 0, first 0 to graph 1, first 0 nohead lc rgb "#888888" dt 2
set arrow 2 from 1.15, graph 0 to 1.15, graph 1 nohead lc rgb "#888888" dt 2
plot "sweep.csv" using (has("length") && !has("no-tagging") ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 7 ps 0.6 lc rgb "#3182bd" title "length 0.025-0.4, tagging", \
     "" using (has("length") && has("no-tagging") ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 6 ps 0.6 lc rgb "#fdae6b" title "length 0.025-0.4, no tagging", \
     "" using (has("tau") ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 4 ps 0.8 lc rgb "#756bb1" title "tau 8, 15 (edges)", \
     "" using ((has("P ") || is("no-smoothness")) ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 8 ps 0.8 lc rgb "#31a354" title "removal: P 15, 45, no smoothness", \
     "" using (is("method mcg") ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 3 ps 1.0 lc rgb "#636363" title "mcg", \
     "" using (is("default") ? column("patches_vs_ref") : 1/0):"coverage_minus_chains" \
       with points pt 7 ps 1.2 lc rgb "#de2d26" title "default (length 0.1, tagging 0.02)"

set title "fitted deviation against patches"
set ylabel "rms deviation / rms deviation of 'tau 15'"
set key inside right top
unset arrow 1
set logscale y
plot "sweep.csv" using (has("length") && !has("no-tagging") ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 7 ps 0.6 lc rgb "#3182bd" title "length 0.025-0.4, tagging", \
     "" using (has("length") && has("no-tagging") ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 6 ps 0.6 lc rgb "#fdae6b" title "length 0.025-0.4, no tagging", \
     "" using (has("tau") ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 4 ps 0.8 lc rgb "#756bb1" title "tau 8, 15 (edges)", \
     "" using ((has("P ") || is("no-smoothness")) ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 8 ps 0.8 lc rgb "#31a354" title "removal: P 15, 45, no smoothness", \
     "" using (is("method mcg") ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 3 ps 1.0 lc rgb "#636363" title "mcg", \
     "" using (is("default") ? column("patches_vs_ref") : 1/0):"dev_rms_vs_ref" \
       with points pt 7 ps 1.2 lc rgb "#de2d26" title "default (length 0.1, tagging 0.02)"
unset multiplot

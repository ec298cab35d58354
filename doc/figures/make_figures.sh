#!/usr/bin/env bash
# Makes the figures of doc/figures/ from screenshots of the tool's HTML viewer (doc/viewer.md):
#   <mesh>_stages.png     the stages side by side, as the paper's Fig. 9: mcg, sc, pf, fc, fc + removal
#   <mesh>_deviation.png  the B-spline surfaces of `qmp fit` coloured by their deviation from the mesh
#   <mesh>_zebra.png      the same surfaces in reflection lines (the page's zebra mode)
#   <mesh>_coverage.png   partitions with several feature settings, the feature edges they miss in purple
# Usage: doc/figures/make_figures.sh [BUILD_DIR [FIGURE...]]   (default: build, every figure; run
# from anywhere). FIGURE is a file name without .png (rockerarm_stages, casting_coverage, ...).
# Needs the built tool, the shared meshes (../shared/meshes beside the repository), headless
# Chromium, ImageMagick and jq (Debian: chromium imagemagick jq).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$root/build}" && pwd)
qmp=$build/bin/qmp
cd "$root"  # the pages name the meshes as ../shared/meshes/...
meshes=../shared/meshes
out=$root/doc/figures
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
font=$(fc-match -f '%{file}' 'DejaVu Sans' 2>/dev/null || true)
shift || true
wanted=("$@")
# wants FIGURE: whether FIGURE is to be made (all of them when none is named)
wants() {
  [ ${#wanted[@]} -eq 0 ] && return 0
  local w
  for w in "${wanted[@]}"; do [ "$w" = "$1" ] && return 0; done
  return 1
}

# shot URL PNG WIDTH,HEIGHT: a headless Chromium screenshot of a page of the viewer.
shot() {
  local profile
  profile=$(mktemp -d)
  timeout 300 chromium --headless --no-sandbox --disable-gpu --use-gl=swiftshader --enable-unsafe-swiftshader \
    --disable-quic --no-first-run --disable-background-networking --disable-component-update --disable-sync \
    --user-data-dir="$profile" --hide-scrollbars --window-size="$3" --virtual-time-budget=10000 \
    --screenshot="$2" "file://$1" 2>/dev/null
  rm -rf "$profile"
  [ -s "$2" ] || { echo "make_figures: no screenshot of $1" >&2; exit 1; }
}

# tile PNG LABEL LABEL_HEIGHT OUT: the screenshot trimmed to a 340 x 340 tile, LABEL under it in a
# band LABEL_HEIGHT pixels high (26 for one line, 42 for two).
tile() {
  convert "$1" -trim +repage -resize 330x330 -gravity center -background white -extent 340x340 \
    -gravity south -splice "0x$3" ${font:+-font "$font"} -pointsize 13 -annotate +0+5 "$2" "$4"
}

# row OUT TILE...: the tiles side by side, as a palette PNG.
row() {
  local out_png=$1
  shift
  convert "$@" +append -colors 256 -strip "PNG8:$out_png"
  echo "wrote $out_png ($(stat -c %s "$out_png") bytes)"
}

# stages NAME MESH VIEW [partition options]: one run per method, composed into one report whose
# stages all hold their paths (the page's stage switch), then one screenshot per stage.
stages() {
  local name=$1 mesh=$2 view=$3
  shift 3
  for m in mcg sc pf fc; do
    "$qmp" partition "$mesh" --method $m "$@" --report "$tmp/$name-$m.json" --quiet
  done
  "$qmp" partition "$mesh" --method fc --stages "$@" --report "$tmp/$name-removal.json" --quiet
  jq --slurpfile mcg "$tmp/$name-mcg.json" --slurpfile sc "$tmp/$name-sc.json" \
     --slurpfile pf "$tmp/$name-pf.json" --slurpfile fc "$tmp/$name-fc.json" '
    def geometry($r): . + {paths: $r[0].paths, face_patch: $r[0].face_patch};
    .stages |= map(if .name == "mcg" then geometry($mcg) elif .name == "sc" then geometry($sc)
                   elif .name == "pf" then geometry($pf) elif .name == "fc" then geometry($fc) else . end)' \
     "$tmp/$name-removal.json" > "$tmp/$name-stages.json"
  "$qmp" view "$mesh" "$tmp/$name-stages.json" -o "$tmp/$name.html" > /dev/null
  local tiles=()
  for s in mcg sc pf fc removal; do
    shot "$tmp/$name.html#figure&stage=$s&view=$view&layers=surface,patches,paths,features,extraordinary,tjunctions" \
         "$tmp/$name-$s.png" 700,700
    local label
    label=$(jq -r --arg s $s '.stages[] | select(.name == $s) |
      "\(if .name == "removal" then "fc + removal" else .name end): \(.patches) patches, \(.t_junctions) T-junctions, G_W \(.cost | floor)"' \
      "$tmp/$name-stages.json")
    tile "$tmp/$name-$s.png" "$label" 26 "$tmp/$name-$s-tile.png"
    tiles+=("$tmp/$name-$s-tile.png")
  done
  row "$out/${name}_stages.png" "${tiles[@]}"
}

# coverage NAME MESH VIEW LABEL OPTIONS [LABEL OPTIONS ...]: one partition per setting (the
# tool's default partition with OPTIONS added), side by side on the grey surface: the paths by
# cost, the feature edges off the paths in purple.
coverage() {
  local name=$1 mesh=$2 view=$3 k=0
  shift 3
  local tiles=()
  while [ $# -ge 2 ]; do
    local setting=$1 options=$2
    shift 2
    k=$((k + 1))
    # shellcheck disable=SC2086  # OPTIONS is a list of options
    "$qmp" partition "$mesh" $options --report "$tmp/$name-$k.json" --html "$tmp/$name-$k.html" --quiet
    shot "$tmp/$name-$k.html#figure&view=$view&layers=surface,paths,uncovered" "$tmp/$name-$k.png" 700,700
    local label
    label=$(jq -r --arg s "$setting" '"\($s)\n\(.patches) patches, coverage \(.feature_coverage.weight * 1000 | round / 1000)"' \
      "$tmp/$name-$k.json")
    tile "$tmp/$name-$k.png" "$label" 42 "$tmp/$name-$k-tile.png"
    tiles+=("$tmp/$name-$k-tile.png")
  done
  row "$out/${name}_coverage.png" "${tiles[@]}"
}

# deviation NAME MESH VIEW FIGURE OPTIONS [fit options]: the page of `qmp fit --html` with the
# address options OPTIONS, its panel with the legend, as NAME_FIGURE.png.
deviation() {
  local name=$1 mesh=$2 view=$3 figure=$4 options=$5
  shift 5
  [ -s "$tmp/$name-fit.html" ] || "$qmp" fit "$mesh" "$@" --html "$tmp/$name-fit.html" --quiet
  shot "$tmp/$name-fit.html#view=$view$options" "$tmp/$name-$figure.png" 1100,700
  convert "$tmp/$name-$figure.png" -colors 256 -strip "PNG8:$out/${name}_$figure.png"
  echo "wrote $out/${name}_$figure.png ($(stat -c %s "$out/${name}_$figure.png") bytes)"
}

settings=("default" "" "no smoothness" "--no-smoothness"
          "length 0.05, no tagging, no smoothness" "--feature-length 0.05 --no-tagging --no-smoothness"
          "tau 15" "--tau 15")
if wants rockerarm_stages; then stages rockerarm "$meshes/paper/rockerarm.obj" 1,0.8,1.6; fi
if wants fandisk_stages; then stages fandisk "$meshes/paper/fandisk.off" -1,0.6,1.4; fi
if wants bunny_stages; then stages bunny "$meshes/organic/bunny.obj" 0.3,0.25,1 --epsilon 0.2; fi
if wants rockerarm_deviation; then deviation rockerarm "$meshes/paper/rockerarm.obj" 1,0.8,1.6 deviation "" --method fc --samples-per-quad 4; fi
if wants rockerarm_zebra; then deviation rockerarm "$meshes/paper/rockerarm.obj" 1,0.8,1.6 zebra "&zebra=16" --method fc --samples-per-quad 4; fi
if wants casting_coverage; then coverage casting "$meshes/cad/casting.obj" 0.2,1,0.9 "${settings[@]}"; fi
if wants rockerarm_coverage; then coverage rockerarm "$meshes/paper/rockerarm.obj" 1,0.8,1.6 "${settings[@]}"; fi
if wants drillhole_coverage; then coverage drillhole "$meshes/paper/drillhole.off" 1,0.8,1.6 "${settings[@]}"; fi

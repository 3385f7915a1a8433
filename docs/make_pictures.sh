#!/usr/bin/env bash
# Regenerates every picture under docs/pictures/ with the built programs
# alone (no other tools):
#
#   docs/make_pictures.sh [BUILD_DIR]        BUILD_DIR defaults to ./build
#
# For each mesh: <mesh>_components.png, four views coloured by component
# with the skeleton drawn over them (skeletal edges solid red, virtual edges
# dashed blue), and <mesh>_skeleton.png, coloured by the branch whose ATL
# holds each face, with the skeleton. For the cow also cow_profiles.svg,
# the sweep profiles F(t) and H(t) of every branch, and readme.png, the
# README's picture: one large three-quarter view of the decomposed cow.
#
# The meshes are the five bundled in data/ and, when ../shared/data/meshes
# is there, horse, armadillo, man and the four Princeton Segmentation
# Benchmark models; without it their pictures are left as they are. The
# pictures depend only on the meshes and the library (the renderer is
# deterministic), so a rerun changes a file only when the decomposition
# did. Use a Release build: a Debug one takes a few times longer.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(dirname "$here")"
build="${1:-./build}"
if [ ! -x "$build/examples/meshdecomp" ]; then
    echo "make_pictures.sh: no $build/examples/meshdecomp; build first: cmake --build $build" >&2
    exit 1
fi
prog="$(cd "$build/examples" && pwd)/meshdecomp"
out="$here/pictures"
shared="$root/../shared/data/meshes"
mkdir -p "$out"

# Sizes keep the committed pictures near 3 MB in all; set these variables
# for larger ones.
grid_size="${GRID_SIZE:-960x720}"          # four views of 480x360
skeleton_size="${SKELETON_SIZE:-600x450}"  # one view
readme_size="${README_SIZE:-1000x750}"

# name|folder|up axis|camera options (default: the renderer's three-quarter
# view). Most meshes are y-up; man, horse and the PSB table are z-up (the
# table lies on its top, and the renderer has no downward up axis, so it
# is drawn legs up). The flat pliers and bird are seen from higher up, so
# that their outline shows, and the armadillo from the front.
meshes=(
    "cow|$root/data|y|"
    "hand|$root/data|y|"
    "elephant|$root/data|y|"
    "cactus|$root/data|y|"
    "fandisk|$root/data|y|"
)
if [ -d "$shared" ]; then
    meshes+=(
        "horse|$shared|z|"
        "armadillo|$shared|y|--view=210,20"
        "man|$shared|z|"
        "psb_ant_81|$shared|y|"
        "psb_bird_244|$shared|y|--view=30,50"
        "psb_plier_201|$shared|y|--view=20,60"
        "psb_table_141|$shared|z|"
    )
else
    echo "make_pictures.sh: no $shared: only the bundled meshes" >&2
fi

for row in "${meshes[@]}"; do
    IFS='|' read -r name dir up view <<<"$row"
    extra=()
    if [ "$name" = cow ]; then extra=(--plot "$out/cow_profiles.svg"); fi
    echo "make_pictures.sh: $name"
    # run from the mesh's folder, so that titles name the file, not a path
    (
        cd "$dir"
        "$prog" "$name.obj" --quiet --up "$up" ${view:+"$view"} --render "$out/${name}_components.png" \
            --views 4 --size "$grid_size" --skeleton-overlay ${extra[@]+"${extra[@]}"}
        "$prog" "$name.obj" --quiet --up "$up" ${view:+"$view"} --render "$out/${name}_skeleton.png" \
            --size "$skeleton_size" --color-by branch --skeleton-overlay
        if [ "$name" = cow ]; then
            "$prog" "$name.obj" --quiet --render "$out/readme.png" --size "$readme_size"
        fi
    )
done

# The gallery (docs/gallery.md): for the first training model of each
# category of the benchmark's own folder, our components beside the first
# human segmentation, drawn the same way. Left as it is without the folder.
psb="$root/../shared/data/psb"
gallery_size="${GALLERY_SIZE:-360x360}"
if [ -f "$psb/CATEGORIES.tsv" ]; then
    mkdir -p "$out/gallery"
    seen=" "
    tail -n +2 "$psb/CATEGORIES.tsv" | while IFS=$'\t' read -r id category; do
        case "$seen" in *" $category "*) continue ;; esac
        seen="$seen$category "
        echo "make_pictures.sh: gallery $category ($id)"
        (
            cd "$psb"
            "$prog" "$id.off" --quiet --render "$out/gallery/${id}_ours.png" --size "$gallery_size"
            "$prog" "$id.off" --quiet --render "$out/gallery/${id}_human.png" --size "$gallery_size" \
                --render-labels "seg/$id/${id}_0.seg"
        )
    done
else
    echo "make_pictures.sh: no $psb: the gallery is left as it is" >&2
fi

echo "make_pictures.sh: $(find "$out" -type f | wc -l) files in $out, $(du -sh "$out" | cut -f1) in all"

#!/usr/bin/env bash
# Regenerates the documentation figures from fresh `loom` runs.
#
#   scripts/figures.sh sim2d|fit|sim3d|fabric [--quick]
#
# sim2d: runs `loom sim2d` for the single circle and for random fiber packings (data in
# out/figures/), then plots docs/figures/sim2d_fig{3,4,5}.png (Figs. 3-5 of the Xia et al.
# supplement) with scripts/plot/sim2d.py. --quick divides the packing configurations by 50
# and the rays by 10, for a fast preview.
#
# Environment: SIM2D_CONFIGS (packings per fiber radius, default 500 as in the paper),
# BUILD_DIR (default build), PYTHON (default /usr/bin/python3, which has
# Debian's python3-matplotlib and python3-numpy).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
usage="usage: scripts/figures.sh sim2d|fit|sim3d|fabric [--quick]"

build_dir="$(realpath -m "${BUILD_DIR:-$root/build}")"
loom="$build_dir/loom"
python="${PYTHON:-/usr/bin/python3}"

sim2d() {
    local configs=${SIM2D_CONFIGS:-500} rays=1000000
    if [[ "${1:-}" == "--quick" ]]; then
        configs=$((configs / 50))
        rays=$((rays / 10))
    fi
    [[ -x "$loom" ]] || { echo "figures: error: $loom not found (build Loom first)" >&2; exit 2; }
    local sigma_a=0,0.02,0.05,0.1,0.2,0.5
    local single=out/figures/sim2d_single.json random=out/figures/sim2d_random.json
    mkdir -p out/figures docs/figures

    echo "figures: writing $single"
    "$loom" sim2d --fibers single --thread-radius 10 --rays "$rays" --sigma-a "$sigma_a" \
        --bins 360 --seed 1 --out "$single"
    echo "figures: writing $random"
    "$loom" sim2d --fibers random --thread-radius 10 --fiber-radius 0.5,1,1.5,2,2.5,3,3.5,4 \
        --gap 0.05 --attempts 20000 --configs "$configs" --rays "$rays" --sigma-a "$sigma_a" \
        --bins 360 --seed 1 --out "$random"

    local plot=("$python" scripts/plot/sim2d.py)
    echo "figures: writing docs/figures/sim2d_fig3.png"
    "${plot[@]}" fig3 docs/figures/sim2d_fig3.png "$single"
    echo "figures: writing docs/figures/sim2d_fig4.png"
    "${plot[@]}" fig4 docs/figures/sim2d_fig4.png "$single" "$random" --sigma-a 0 --radii 0.5,1,2,4
    echo "figures: writing docs/figures/sim2d_fig5.png"
    "${plot[@]}" fig5 docs/figures/sim2d_fig5.png "$single" "$random"
}

fit() {
    local configs=${SIM2D_CONFIGS:-500} rays=1000000
    if [[ "${1:-}" == "--quick" ]]; then
        configs=$((configs / 50))
        rays=$((rays / 10))
    fi
    [[ -x "$loom" ]] || { echo "figures: error: $loom not found (build Loom first)" >&2; exit 2; }
    local random=out/figures/sim2d_random.json angles=out/figures/sim2d_angles.json
    [[ -f "$random" ]] || { echo "figures: error: $random is missing (run scripts/figures.sh sim2d first)" >&2; exit 2; }
    mkdir -p out/figures docs/figures
    if [[ -f "$angles" ]]; then
        echo "figures: reusing $angles (delete it to simulate again)"
    else
        echo "figures: writing $angles"
        "$loom" sim2d --fibers random --thread-radius 10 --fiber-radius 1 --gap 0.05 \
            --attempts 20000 --configs "$configs" --rays "$rays" \
            --sigma-a 0,0.02,0.05,0.1,0.2,0.5 --theta-i 0,10,20,30,40,50,60,70,80 \
            --bins 360 --seed 2 --out "$angles"
    fi

    local model tables=()
    for model in thread zhu zhu-improved; do
        echo "figures: fitting $model"
        "$loom" fit --target "$random" --fiber-radius 0.5,1,2,4 --model "$model" \
            --out "out/figures/fit_sweep_$model.json"
        "$loom" fit --target "$angles" --model "$model" --out "out/figures/fit_angles_$model.json"
        "$loom" fit --target "$angles" --model "$model" --joint \
            --out "out/figures/fit_joint_$model.json"
        tables+=("out/figures/fit_sweep_$model.json" "out/figures/fit_angles_$model.json"
            "out/figures/fit_joint_$model.json")
    done

    local plot=("$python" scripts/plot/fit.py)
    echo "figures: writing docs/figures/fit_fig6.png"
    "${plot[@]}" fig6 docs/figures/fit_fig6.png out/figures/fit_angles_thread.json \
        out/figures/fit_joint_thread.json --sigma-a 0.05
    echo "figures: writing docs/figures/fit_fig7.png"
    "${plot[@]}" fig7 docs/figures/fit_fig7.png out/figures/fit_sweep_thread.json
    echo "figures: writing docs/figures/fit_fig8.png"
    "${plot[@]}" fig8 docs/figures/fit_fig8.png out/figures/fit_angles_{thread,zhu,zhu-improved}.json \
        out/figures/fit_joint_{thread,zhu,zhu-improved}.json --sigma-a 0.05
    echo "figures: writing docs/fit_errors.md"
    "${plot[@]}" table docs/fit_errors.md "${tables[@]}" >/dev/null
}

sim3d() {
    local configs=${SIM3D_CONFIGS:-50} rays=1000000
    if [[ "${1:-}" == "--quick" ]]; then
        configs=$((configs / 10))
        rays=$((rays / 10))
    fi
    [[ -x "$loom" ]] || { echo "figures: error: $loom not found (build Loom first)" >&2; exit 2; }
    local rough=out/figures/sim3d_rough.json
    mkdir -p out/figures docs/figures
    if [[ -f "$rough" ]]; then
        echo "figures: reusing $rough (delete it to simulate again)"
    else
        echo "figures: writing $rough"
        "$loom" sim3d --fibers random --thread-radius 10 --fiber-radius 1 --gap 0.05 \
            --attempts 20000 --configs "$configs" --rays "$rays" --sigma-a 0,0.05 \
            --theta-i 0,30,60 --bins 360 --theta-bins 90 --roughness 0.1 --seed 3 --out "$rough"
    fi
    echo "figures: writing docs/figures/sim3d_fig10.png"
    "$python" scripts/plot/sim3d.py fig10 docs/figures/sim3d_fig10.png "$rough" --sigma-a 0
    echo "figures: fitting the thread model in theta and phi"
    "$loom" fit --target "$rough" --sigma-a 0.05 --theta-i 30 --out out/figures/fit_sim3d.json \
        --plot docs/figures/sim3d_fit.png
}

# Two-scale fabric (issue 8): the Fig. 11 comparison, cloth on a cylinder for plain, twill
# and satin, the Fig. 12 sweep (longitudinal roughness x yarn amplitude, measured) and
# Fig. 13's two rayon plain weaves. --quick renders at a quarter of the samples.
fabric() {
    local spp=256 fig11_spp=4096
    [[ "${1:-}" == "--quick" ]] && { spp=64; fig11_spp=512; }
    [[ -x "$loom" ]] || { echo "figures: error: $loom not found (build Loom first)" >&2; exit 2; }
    local out=out/figures/fabric plot=("$python" scripts/plot/renders.py)
    mkdir -p "$out" docs/figures
    render() { "$loom" render "$@" --no-preview -q; }

    echo "figures: Fig. 11, two-scale against brute force"
    render scenes/yarn_plane/two_scale.xml -D spp=$fig11_spp --seed 1 --out "$out/fig11_two_scale.pfm"
    render scenes/yarn_plane/brute_force.xml -D spp=$fig11_spp --seed 2 --out "$out/fig11_brute_force.pfm"
    "${plot[@]}" compare docs/figures/fabric_fig11.png "$out/fig11_two_scale.pfm" \
        "$out/fig11_brute_force.pfm" --report docs/figures/fabric_fig11.txt

    # Patches: the repeat of each pattern woven closed at 30 threads per cm (a cotton or
    # rayon plain weave's density), threads 0.9 of their spacing, sections flattened to
    # fit; each lies on the cylinder at its own size.
    local cylinders=()
    for pattern in plain twill:2/1 satin:5; do
        local name=${pattern%%:*}
        "$loom" weave --pattern "$pattern" --density 30 --thickness 0.9 --out "$out/$name.json" -q
        echo "figures: cloth on a cylinder, $pattern"
        render scenes/fabric_cylinder.xml -D spp=$spp -D patch="$PWD/$out/$name.json" \
            -D warp_sigma=0.05,0.3,0.6 -D weft_sigma=0.05,0.3,0.6 \
            --out "$out/cylinder_$name.pfm"
        cylinders+=("$out/cylinder_$name.pfm")
    done
    "${plot[@]}" sheet docs/figures/fabric_cylinders.png "${cylinders[@]}" --cols 3 \
        --col-label "plain" --col-label "2/1 twill" --col-label "5-shaft satin" \
        --title "Two-scale cloth on a cylinder (thread BCSDF fitted to sim3d)"

    # Fig. 12 on a weft-faced satin: its floats run around the cylinder, so the light to the
    # left draws a band down it (a warp-faced satin's vertical floats cannot reflect it to
    # a camera that is also above the cloth); the band's width and edge are measured and
    # written under each render. The light is a fifth of the default's size (as bright
    # in all): a large light blurs the band's edge as much as the roughness does.
    echo "figures: Fig. 12, longitudinal roughness x yarn amplitude (weft-faced satin)"
    "$loom" weave --pattern scenes/satin5_weft.wif --flatness 0.6 --density 30 \
        --out "$out/satin_weft.json" -q
    local sweep=() patch="$PWD/$out/satin_weft.json"
    for height in 0.125 0.25 0.5 1; do
        for alpha in 0.25 0.5 1; do
            render scenes/fabric_cylinder.xml -D spp=$spp -D res=384 -D patch="$patch" \
                -D alpha_scale=$alpha -D height_scale=$height \
                -D light_size=3 -D light_radiance=5000 \
                -D warp_sigma=0.05,0.3,0.6 -D weft_sigma=0.05,0.3,0.6 \
                --out "$out/fig12_h${height}_a${alpha}.pfm"
            sweep+=("$out/fig12_h${height}_a${alpha}.pfm")
        done
    done
    # Renders whose band the measure cannot separate are listed as such (exit code 2).
    local band=("$build_dir/bench/highlight_band" --rows 0.5)
    "${band[@]}" "${sweep[@]}" > docs/figures/fabric_fig12.txt || true
    local captions=()
    while IFS= read -r line; do captions+=(--caption "$line"); done \
        < <("${band[@]}" --captions "${sweep[@]}" || true)
    "${plot[@]}" sheet docs/figures/fabric_fig12.png "${sweep[@]}" --cols 3 "${captions[@]}" \
        --col-label "α × 0.25" --col-label "α × 0.5" --col-label "α × 1" \
        --row-label "amplitude × 0.125" --row-label "amplitude × 0.25" \
        --row-label "amplitude × 0.5" --row-label "amplitude × 1" \
        --title "Fig. 12: roughness α × yarn amplitude; band width and edge in cylinder widths"

    # Fig. 13: the paper's two rayon plain weaves, pink on pink and blue warp on pink weft
    # (sigma_a per thread radius: pink absorbs green most, blue absorbs red).
    echo "figures: Fig. 13, two rayon plain weaves"
    local plain="$PWD/$out/plain.json" pink=0.05,0.9,0.4 blue=0.9,0.5,0.05
    render scenes/fabric_cylinder.xml -D spp=$spp -D patch="$plain" \
        -D warp_sigma=$pink -D weft_sigma=$pink --out "$out/fig13_pink.pfm"
    render scenes/fabric_cylinder.xml -D spp=$spp -D patch="$plain" \
        -D warp_sigma=$blue -D weft_sigma=$pink --out "$out/fig13_blue_pink.pfm"
    "${plot[@]}" sheet docs/figures/fabric_fig13.png "$out/fig13_pink.pfm" \
        "$out/fig13_blue_pink.pfm" --cols 2 --col-label "pink on pink" \
        --col-label "blue warp, pink weft" \
        --title "Fig. 13: rayon plain weaves, 30 threads per cm"
}

cd "$root"
case "${1:-}" in
    sim2d | fit | sim3d | fabric)
        kind="$1"
        shift
        if (($# > 1)) || [[ $# -eq 1 && "$1" != "--quick" ]]; then
            echo "$usage" >&2
            exit 2
        fi
        "$kind" "$@"
        ;;
    *)
        echo "$usage" >&2
        exit 2
        ;;
esac

#!/bin/sh
# render.sbatch -- durer on a Slurm cluster (docs/distributed.md): one tile
# per task of a job array, then a merge job that waits for them.
#
#   sbatch --array=0-$((N-1)) render.sbatch tile SCENE DIR -- [render options]
#   sbatch --dependency=afterok:ARRAY_JOB render.sbatch merge OUT DIR
#
# (tools/slurm/submit does both.)  Task K of the N in the array renders the
# band of rows --cropwindow 0,1,K/N,(K+1)/N to DIR/tile-K.exr (with every
# AOV channel); the merge job puts DIR/tile-*.exr together into OUT, any
# format, bit-identical to a single `durer render SCENE -o OUT [options]`.
# DIR, SCENE (with its OBJ files) and durer ($DURER, or `durer` on PATH)
# must be at the same paths on every node: a shared folder.
#SBATCH --job-name=durer
#SBATCH --ntasks=1
#SBATCH --output=durer-%A_%a.log
set -u
durer=${DURER:-durer}
mode=${1:-}
case $mode in
tile)
    [ $# -ge 3 ] || { echo "render.sbatch tile SCENE DIR -- [render options]" >&2; exit 1; }
    scene=$2 dir=$3
    shift 3
    [ "${1:-}" = -- ] && shift
    k=${SLURM_ARRAY_TASK_ID:?not an array task}
    n=${SLURM_ARRAY_TASK_COUNT:?not an array task}
    window=$(awk -v k="$k" -v n="$n" 'BEGIN { printf "0,1,%.17g,%.17g", k / n, (k + 1) / n }')
    exec "$durer" render "$scene" --quiet "$@" --cropwindow "$window" --aov "$dir/tile-$k.exr"
    ;;
merge)
    [ $# -ge 3 ] || { echo "render.sbatch merge OUT DIR [merge options]" >&2; exit 1; }
    out=$2 dir=$3
    shift 3
    exec "$durer" merge --quiet "$@" -o "$out" "$dir"/tile-*.exr
    ;;
*)
    echo "render.sbatch: the first argument is tile or merge" >&2
    exit 1
    ;;
esac

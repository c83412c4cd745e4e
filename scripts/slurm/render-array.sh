#!/usr/bin/env bash
# Renders a scene's frames across a Slurm cluster: one `sbatch --array`
# job whose task K runs `illum render SCENE --shard K/N` (the frames f with
# f mod N = K), then a job that starts when every task has succeeded
# (--dependency=afterok), checks that every frame exists and encodes the
# movie. OUTDIR must be on a file system that every node sees (docs/cluster.md).
#
#   scripts/slurm/render-array.sh SCENE OUTDIR [--nodes-frames N | --tasks N]
#       [--turntable N] [--illum PATH] [--cpus-per-task C] [--fps R] [--no-movie]
#       [-- SBATCH-ARGS...]
#
# --nodes-frames N: frames per array task (default 10); --tasks N instead
# fixes the task count. The job ids are printed: "render JOBID", "finish JOBID".
set -euo pipefail

usage() { sed -n '2,14p' "$0" | sed 's/^# \{0,1\}//' >&2; exit 2; }

[ $# -ge 2 ] || usage
scene=$1 outdir=$2
shift 2
frames_per_task=10 tasks="" turntable="" cpus=1 fps="" movie=1
illum=$(command -v illum || true)
sbatch_args=()
while [ $# -gt 0 ]; do
  case $1 in
    --nodes-frames) frames_per_task=$2; shift 2 ;;
    --tasks) tasks=$2; shift 2 ;;
    --turntable) turntable=$2; shift 2 ;;
    --illum) illum=$2; shift 2 ;;
    --cpus-per-task) cpus=$2; shift 2 ;;
    --fps) fps=$2; shift 2 ;;
    --no-movie) movie=0; shift ;;
    --) shift; sbatch_args=("$@"); break ;;
    *) echo "render-array.sh: unknown option $1" >&2; usage ;;
  esac
done
positive() { [[ $2 =~ ^[1-9][0-9]*$ ]] || { echo "render-array.sh: $1 takes a positive count, not '$2'" >&2; exit 2; }; }
positive --nodes-frames "$frames_per_task"
positive --cpus-per-task "$cpus"
[ -z "$tasks" ] || positive --tasks "$tasks"
[ -z "$turntable" ] || positive --turntable "$turntable"
[ -n "$illum" ] && [ -x "$illum" ] || { echo "render-array.sh: no illum program (give --illum PATH)" >&2; exit 2; }
[ -f "$scene" ] || { echo "render-array.sh: $scene: no such file" >&2; exit 1; }

# Absolute paths: the tasks run on other nodes, in other folders.
illum=$(realpath "$illum")
scene=$(realpath "$scene")

render_args=()
if [ -n "$turntable" ]; then
  frames=$turntable scene_fps=30
  render_args=(--turntable "$turntable")
else
  # A scene illum cannot read stops here, with illum's message.
  info=$("$illum" frames "$scene")
  read -r frames _ scene_fps _ <<<"$info"
fi
# Only once the scene reads: a refused one leaves no folder behind.
mkdir -p "$outdir/slurm"
outdir=$(realpath "$outdir")
fps=${fps:-$scene_fps}
[ -n "$tasks" ] || tasks=$(( (frames + frames_per_task - 1) / frames_per_task ))
[ "$tasks" -le "$frames" ] || tasks=$frames
pattern="$outdir/frame_%05d.png"

q() { printf '%q ' "$@"; }
cat > "$outdir/slurm/render.sbatch" <<JOB
#!/usr/bin/env bash
# Task K of $tasks: the frames f with f mod $tasks = K, those already there skipped.
set -euo pipefail
exec $(q "$illum") render $(q "$scene") ${render_args[*]+$(q "${render_args[@]}")} --shard "\$SLURM_ARRAY_TASK_ID/$tasks" \\
  --skip-existing --threads "\${SLURM_CPUS_PER_TASK:-$cpus}" -o $(q "$pattern")
JOB
cat > "$outdir/slurm/finish.sbatch" <<JOB
#!/usr/bin/env bash
# Every frame must be there; then the movie.
set -euo pipefail
missing=0
for ((f = 0; f < $frames; f++)); do
  file=\$(printf $(q "$pattern") "\$f")
  [ -s "\$file" ] || { echo "missing frame \$f: \$file" >&2; missing=\$((missing + 1)); }
done
[ "\$missing" -eq 0 ] || { echo "\$missing of $frames frames missing" >&2; exit 1; }
echo "all $frames frames present"
if [ $movie -eq 1 ]; then
  $(q "$illum") encode $(q "$pattern") -o $(q "$outdir/movie.mp4") --fps $(q "$fps")
  echo "encoded $(q "$outdir/movie.mp4")"
fi
JOB

render_id=$(sbatch --parsable --job-name=illum-render --array="0-$((tasks - 1))" \
  --cpus-per-task="$cpus" --output="$outdir/slurm/render-%A_%a.log" \
  ${sbatch_args[@]+"${sbatch_args[@]}"} "$outdir/slurm/render.sbatch")
render_id=${render_id%%;*}
finish_id=$(sbatch --parsable --job-name=illum-finish --dependency="afterok:$render_id" \
  --output="$outdir/slurm/finish-%j.log" ${sbatch_args[@]+"${sbatch_args[@]}"} \
  "$outdir/slurm/finish.sbatch")
finish_id=${finish_id%%;*}
echo "render $render_id ($tasks tasks, $frames frames)"
echo "finish $finish_id"

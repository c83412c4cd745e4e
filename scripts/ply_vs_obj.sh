#!/usr/bin/env bash
# Load time of one 1M-vertex "scan" as binary PLY and as OBJ (issue 18: the
# PLY must load at least 3x faster). Writes a 1000 x 1000 grid bent into a
# bumpy dome (2M triangles, positions only, as a scanner writes them) both
# ways into $OUT (default build/ply_vs_obj), then times `illum render` of
# each at 64 x 48, where the frame is a few milliseconds and the load is the
# rest. Prints the best of $RUNS (default 3) wall times of each.
#   scripts/ply_vs_obj.sh build/release/illum
set -euo pipefail
cd "$(dirname "$0")/.."
illum=${1:-build/release/illum}
out=${OUT:-build/ply_vs_obj}
runs=${RUNS:-3}
mkdir -p "$out"
python3 - "$out" <<'PY'
import array, math, sys
out = sys.argv[1]
n = 1000
xyz = array.array("f")
for j in range(n):
    for i in range(n):
        u, v = i / (n - 1) * 2 - 1, j / (n - 1) * 2 - 1
        z = 1.0 - 0.5 * (u * u + v * v) + 0.02 * math.sin(40 * u) * math.cos(37 * v)
        xyz.extend((u, v, z))
faces = array.array("i")
for j in range(n - 1):
    for i in range(n - 1):
        a = j * n + i
        faces.extend((a, a + 1, a + n + 1, a, a + n + 1, a + n))
nf = len(faces) // 3
with open(f"{out}/scan.ply", "wb") as f:
    f.write((f"ply\nformat binary_little_endian 1.0\nelement vertex {n * n}\n"
             "property float x\nproperty float y\nproperty float z\n"
             f"element face {nf}\nproperty list uchar int vertex_indices\nend_header\n").encode())
    f.write(xyz.tobytes())
    three = bytes([3])
    body = bytearray()
    fb = faces.tobytes()
    for t in range(nf):
        body += three
        body += fb[12 * t:12 * t + 12]
    f.write(body)
with open(f"{out}/scan.obj", "w") as f:
    f.write("".join(f"v {xyz[3*k]:.6f} {xyz[3*k+1]:.6f} {xyz[3*k+2]:.6f}\n" for k in range(n * n)))
    f.write("".join(f"f {faces[3*t]+1} {faces[3*t+1]+1} {faces[3*t+2]+1}\n" for t in range(nf)))
PY
best() {  # file: the fastest of $runs wall times, in seconds
  local fastest=
  for _ in $(seq "$runs"); do
    local start end
    start=$(date +%s.%N)
    "$illum" render "$1" --width 64 --height 48 --threads 2 -o "$out/$(basename "$1").png" >/dev/null
    end=$(date +%s.%N)
    fastest=$(echo "$end $start $fastest" | awk '{t = $1 - $2; if ($3 == "" || t < $3) print t; else print $3}')
  done
  echo "$fastest"
}
ply=$(best "$out/scan.ply")
obj=$(best "$out/scan.obj")
echo "$ply $obj" | awk '{printf "binary PLY %.2f s, OBJ %.2f s: PLY %.1fx faster\n", $1, $2, $2 / $1}'
ls -l "$out/scan.ply" "$out/scan.obj"

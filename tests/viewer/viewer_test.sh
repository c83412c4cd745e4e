#!/usr/bin/env bash
# illum view in a real window under Xvfb: each key is sent with xdotool, the
# window is captured with xwd, and the picture (below the status line, which
# shows the frame time) must change as the key says, and come back when the
# key is pressed again.  Usage: viewer_test.sh ILLUM SCENE OUTDIR
set -euo pipefail
illum=$1 scene=$2 out=$3
rm -rf "$out"
mkdir -p "$out"
cleanup() {
  local status=$?
  [ -n "${viewer:-}" ] && kill "$viewer" 2>/dev/null || true
  [ -n "${xvfb:-}" ] && kill "$xvfb" 2>/dev/null || true
  # On a failure, what the viewer and the X server said, and the captures kept in $out.
  if [ "$status" -ne 0 ]; then
    echo "viewer log:" >&2
    tail -n 20 "$out/viewer.log" >&2 2>/dev/null || true
    echo "Xvfb log:" >&2
    tail -n 5 "$out/xvfb.log" >&2 2>/dev/null || true
    echo "captures: $(ls "$out" | tr '\n' ' ')" >&2
  fi
}
trap cleanup EXIT

# A free display: Xvfb picks it and writes its number to fd 3.
Xvfb -displayfd 3 -screen 0 800x600x24 -nolisten tcp 3>"$out/display" 2>"$out/xvfb.log" &
xvfb=$!
for _ in $(seq 100); do [ -s "$out/display" ] && break; sleep 0.1; done
export DISPLAY=":$(cat "$out/display")"

# Under AddressSanitizer, leak checking is off for the viewer alone: the
# X11, SDL and D-Bus libraries keep blocks until exit whose stacks cannot be
# unwound to be suppressed by name. Memory errors are still caught, and
# every other test checks illum's own code for leaks.
ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0" \
  "$illum" view "$scene" --threads 2 >"$out/viewer.log" 2>&1 &
viewer=$!
window=$(timeout 60 xdotool search --sync --name "illum view" | head -n 1)

frame() { xdotool getwindowname "$window" | sed -n 's/.*(frame \([0-9]*\)).*/\1/p'; }
wait_frame() {  # until the frame number passes $1
  for _ in $(seq 1200); do
    local f
    f=$(frame)
    [ -n "$f" ] && [ "$f" -gt "$1" ] && return 0
    sleep 0.05
  done
  echo "no new frame after frame $1" >&2
  exit 1
}
# Until no frame has come for 0.4 s: the viewer is idle, waiting for input
# (a frame for an expose event, or a mouse drag's last motions, is done).
settle() {
  local a b
  b=$(frame)
  while :; do
    a=$b
    sleep 0.4
    b=$(frame)
    [ "$a" = "$b" ] && return 0
  done
}
shot() { xwd -id "$window" -silent >"$out/$1.xwd"; }
# The bytes of the picture below the status line: XWD's header, its colour
# map, then 20 rows of bytes_per_line skipped.
picture_offset() {
  local f=$out/$1.xwd
  read -r header _ < <(od -An -tu4 --endian=big -N4 "$f")
  read -r bytes_per_line < <(od -An -tu4 --endian=big -j48 -N4 "$f")
  read -r colours < <(od -An -tu4 --endian=big -j76 -N4 "$f")
  echo $((header + colours * 12 + 20 * bytes_per_line))
}
# (The header holds the window's name, whose frame number changes its size.)
same() { cmp -s -i "$(picture_offset "$1"):$(picture_offset "$2")" "$out/$1.xwd" "$out/$2.xwd"; }
expect_same() { same "$1" "$2" || { echo "FAIL: $3: $1 and $2 differ" >&2; exit 1; }; }
expect_differ() { ! same "$1" "$2" || { echo "FAIL: $3: $1 and $2 are the same" >&2; exit 1; }; }
press() {  # key, name of the capture after it
  local before
  settle
  before=$(frame)
  xdotool key --window "$window" "$1"
  wait_frame "$before"
  shot "$2"
}

wait_frame 0
settle
shot start
press 1 flat;           expect_differ start flat "1 (flat shading)"
press 2 gouraud;        expect_differ flat gouraud "2 (Gouraud shading)"
press 3 phong;          expect_same start phong "3 (back to Phong)"
press m lambert;        expect_differ phong lambert "m (Lambert everywhere)"
for k in 1 2 3 4; do press m "model$k"; done
expect_same start model4 "m, five times (back to each material's own)"
press s no_shadows;     expect_differ start no_shadows "s (shadows off)"
press s shadows;        expect_same start shadows "s (shadows on)"
press f no_fog;         expect_differ start no_fog "f (fog off)"
press f fog;            expect_same start fog "f (fog on)"
press t no_maps;        expect_differ start no_maps "t (maps off)"
press t maps;           expect_same start maps "t (maps on)"
press h help;           expect_differ start help "h (help shown)"
press h no_help;        expect_same start no_help "h (help hidden)"
press a ambient;        expect_differ start ambient "a (the ambient term alone)"
press a diffuse;        expect_differ ambient diffuse "a (the diffuse term alone)"
for k in 3 4 5 6 7 8; do press a "term$k"; done
press a image;          expect_same start image "a, nine times (back to the image)"
press l second_light;   expect_same start second_light "l (selects, changes nothing drawn)"
press Right moved;      expect_differ start moved "Right (the selected light moves)"
press Left moved_back;  expect_differ moved moved_back "Left (it moves back)"
# Orbit with the mouse, then r resets the camera.
before=$(frame)
xdotool mousemove --window "$window" 320 240 mousedown 1 mousemove_relative 60 0 mouseup 1
wait_frame "$before"
settle
shot orbited;           expect_differ moved_back orbited "left drag (orbit)"
press r reset;          expect_same moved_back reset "r (camera reset)"
# The key's press alone: the viewer closes its window on it, and a release
# sent after would find no window (BadWindow).
xdotool keydown --window "$window" q
status=0
wait "$viewer" || status=$?
viewer=
[ "$status" -eq 0 ] || { echo "FAIL: the viewer exited with $status" >&2; exit 1; }
echo "viewer: every key changed the picture as it should"

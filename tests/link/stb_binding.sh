#!/bin/sh
# Which stb the program runs: Debian's libstb, not the copy that libdraco
# bundles and exports (an unknown stb version, which Debian's fixes to
# libstb do not reach). Every symbol is bound at start (LD_BIND_NOW), and
# glibc's loader says where each went (LD_DEBUG=bindings).
# Usage: stb_binding.sh PROGRAM
set -eu
program=$1
bindings=$(LD_BIND_NOW=1 LD_DEBUG=bindings "$program" --version 2>&1 >/dev/null | grep 'stbi_load_from_memory' || true)
if ! printf '%s\n' "$bindings" | grep -q "binding file $program .* to .*/libstb\.so[.0-9]* .*stbi_load_from_memory"; then
  echo "$program: stbi_load_from_memory is not bound to Debian's libstb:" >&2
  printf '%s\n' "$bindings" >&2
  exit 1
fi
echo "$program: stbi_load_from_memory comes from libstb"

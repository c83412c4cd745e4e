#!/usr/bin/env python3
"""Writes fuzz/seeds/gltf_instancing/: programs for fuzz_gltf_instancing.

The target reads its bytes with libFuzzer's FuzzedDataProvider, which takes
integers from the end of the input, most significant byte first, as many
bytes as the range needs: each seed is written in that order, so that it
means the hierarchy named here (see make_gltf in fuzz_gltf_instancing.cpp).
"""
import os

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "seeds", "gltf_instancing")


class Program:
    def __init__(self):
        self.consumed = []  # bytes in the order the provider takes them

    def int(self, value, lo, hi):
        span, shift, digits = hi - lo, 0, []
        while shift < 32 and (span >> shift) > 0:
            digits.append(((value - lo) >> shift) & 0xFF)
            shift += 8
        self.consumed += reversed(digits)  # most significant first

    def bool(self, value):
        self.int(int(value), 0, 255)

    def mesh(self, triangles, indexed=False, bufferless=False, vertices=3):
        self.int(triangles, 0, 1024)
        self.bool(indexed)
        self.bool(bufferless)
        if indexed:
            self.int(vertices, 1, (1 << 22) if bufferless else 4096)

    def node(self, children, nodes, mesh=None, flags=0):
        if mesh is not None:
            flags |= 1 | (mesh << 1)
        self.int(flags, 0, 255)
        self.int(len(children), 0, 4)
        for c in children:
            self.int(c, 0, nodes)

    def scene(self, roots):
        self.bool(roots is not None)
        if roots is not None:
            self.int(len(roots), 0, 3)
            for r in roots:
                self.int(r, 0, self.nodes)

    def start(self, nodes, meshes):
        self.nodes = nodes
        self.int(nodes, 1, 64)
        self.bool(meshes == 2)

    def write(self, name):
        with open(os.path.join(HERE, name), "wb") as f:
            f.write(bytes(reversed(self.consumed)))


def chain(name, nodes, children_of, meshes, roots, mesh_nodes=None, flags_of=None):
    p = Program()
    p.start(nodes, len(meshes))
    for m in meshes:
        p.mesh(**m)
    for n in range(nodes):
        mesh = (mesh_nodes or {}).get(n)
        p.node(children_of(n), nodes, mesh, (flags_of or (lambda n: 0))(n))
    p.scene(roots)
    p.write(name)


os.makedirs(HERE, exist_ok=True)
one = [{"triangles": 12}]
# A single instance: loads.
chain("one-node", 1, lambda n: [], one, [0], {0: 0})
# 24 nodes naming their successor twice: 2^23 instances, refused.
chain("doubling", 24, lambda n: [n + 1, n + 1] if n < 23 else [], one, [0], {23: 0})
# Doubling under the instance cap whose triangles pass the limit.
chain("doubling-triangles", 12, lambda n: [n + 1, n + 1] if n < 11 else [],
      [{"triangles": 8}], [0], {11: 0})
# Cycles: through three nodes, and a node that is its own child.
chain("cycle", 3, lambda n: [(n + 1) % 3], one, [0], {1: 0})
chain("own-child", 2, lambda n: [n], one, None, {0: 0})
# A child one past the last node, and a scene root that is.
chain("no-such-node", 4, lambda n: [4] if n == 2 else [], one, [0, 4], {0: 0})
# Two meshes, no scene (roots: nodes nobody names), zero and mirroring scales.
chain("two-meshes", 6, lambda n: [n + 2] if n < 4 else [],
      [{"triangles": 4}, {"triangles": 2, "indexed": True, "vertices": 4}], None,
      {2: 0, 3: 1, 4: 0, 5: 1}, lambda n: 4 | 8 if n == 4 else (4 | 16 if n == 5 else 0))
# One triangle of four million zero vertices (no buffer), instanced 16 times.
chain("bufferless-vertices", 5, lambda n: [n + 1, n + 1] if n < 4 else [],
      [{"triangles": 1, "indexed": True, "bufferless": True, "vertices": 1 << 22}], [0], {4: 0})
# A 1024-triangle mesh with 4096 vertices in its buffer, under a wide tree.
chain("wide", 9, lambda n: [1, 2, 3, 4] if n == 0 else ([5, 6, 7, 8] if n < 5 else []),
      [{"triangles": 1024, "indexed": True, "vertices": 4096}], [0], {n: 0 for n in range(5, 9)})

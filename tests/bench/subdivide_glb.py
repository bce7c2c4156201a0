#!/usr/bin/env python3
"""Subdivides every triangle of an indexed .glb into four (edge midpoints shared),
keeping the surface and its closedness: a stand-in for a denser scan of the
same model when measuring the mesh path.

  python3 tests/bench/subdivide_glb.py ../shared/models/stanford-dragon/dragon_vrip_res2.glb /tmp/dragon_x4.glb

gives 810,080 triangles and 401,414 vertices (14.5 MB) from the 202,520 of
dragon_vrip_res2.glb. Reads the first primitive's POSITION (float VEC3) and
uint32 indices only; writes POSITION and indices.
"""
import json
import struct
import sys


def main(source, target):
    data = open(source, 'rb').read()
    json_length = struct.unpack_from('<I', data, 12)[0]
    gltf = json.loads(data[20:20 + json_length])
    binary = 20 + json_length + 8
    prim = gltf['meshes'][0]['primitives'][0]
    pos_acc = gltf['accessors'][prim['attributes']['POSITION']]
    idx_acc = gltf['accessors'][prim['indices']]
    assert pos_acc['componentType'] == 5126 and idx_acc['componentType'] == 5125, 'float positions, uint32 indices'
    def view_start(acc):
        view = gltf['bufferViews'][acc['bufferView']]
        return binary + view.get('byteOffset', 0) + acc.get('byteOffset', 0)
    positions = [struct.unpack_from('<3f', data, view_start(pos_acc) + 12 * i) for i in range(pos_acc['count'])]
    indices = struct.unpack_from('<%dI' % idx_acc['count'], data, view_start(idx_acc))
    midpoints = {}

    def midpoint(a, b):
        key = (min(a, b), max(a, b))
        if key not in midpoints:
            pa, pb = positions[a], positions[b]
            midpoints[key] = len(positions)
            positions.append(tuple((pa[k] + pb[k]) / 2 for k in range(3)))
        return midpoints[key]

    out = []
    for t in range(0, len(indices) - 2, 3):
        a, b, c = indices[t:t + 3]
        ab, bc, ca = midpoint(a, b), midpoint(b, c), midpoint(c, a)
        out += [a, ab, ca, ab, b, bc, ca, bc, c, ab, bc, ca]
    pos_bytes = b''.join(struct.pack('<3f', *p) for p in positions)
    idx_bytes = struct.pack('<%dI' % len(out), *out)
    lo = [min(p[k] for p in positions) for k in range(3)]
    hi = [max(p[k] for p in positions) for k in range(3)]
    doc = {
        'asset': {'version': '2.0'},
        'accessors': [{'bufferView': 0, 'componentType': 5126, 'count': len(positions), 'type': 'VEC3', 'min': lo, 'max': hi},
                      {'bufferView': 1, 'componentType': 5125, 'count': len(out), 'type': 'SCALAR'}],
        'buffers': [{'byteLength': len(pos_bytes) + len(idx_bytes)}],
        'bufferViews': [{'buffer': 0, 'byteOffset': 0, 'byteLength': len(pos_bytes)},
                        {'buffer': 0, 'byteOffset': len(pos_bytes), 'byteLength': len(idx_bytes)}],
        'meshes': [{'primitives': [{'mode': 4, 'indices': 1, 'attributes': {'POSITION': 0}}]}],
        'nodes': [{'mesh': 0}], 'scenes': [{'nodes': [0]}], 'scene': 0,
    }
    text = json.dumps(doc).encode()
    text += b' ' * (-len(text) % 4)
    payload = pos_bytes + idx_bytes
    total = 12 + 8 + len(text) + 8 + len(payload)
    with open(target, 'wb') as f:
        f.write(b'glTF' + struct.pack('<II', 2, total) + struct.pack('<I', len(text)) + b'JSON' + text +
                struct.pack('<I', len(payload)) + b'BIN\0' + payload)
    print('%d triangles, %d vertices' % (len(out) // 3, len(positions)))


if __name__ == '__main__':
    main(sys.argv[1], sys.argv[2])

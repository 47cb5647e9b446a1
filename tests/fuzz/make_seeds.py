#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora: OUT/<target>/<seed files>.

Models: resources/examples/*.json, tests/cli/models/*.json, tests/cli/bad/*.json. Mesh files:
resources/examples/meshes, tests/cli/models, tests/fuzz/regressions/<target>, and a unit cube
written here in every variant each reader knows (small: the corpus is a few hundred kB).
Usage: make_seeds.py OUT
"""
import pathlib
import shutil
import struct
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]

CUBE_POINTS = [(0, 0, 0), (1, 0, 0), (1, 1, 0), (0, 1, 0), (0, 0, 1), (1, 0, 1), (1, 1, 1), (0, 1, 1)]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
CUBE_TRIANGLES = [t for q in CUBE_QUADS for t in ((q[0], q[1], q[2]), (q[0], q[2], q[3]))]


def points_text(sep=" "):
    return [sep.join(str(c) for c in p) for p in CUBE_POINTS]


def obj_seeds():
    plain = "".join(f"v {p}\n" for p in points_text())
    plain += "".join("f " + " ".join(str(i + 1) for i in q) + "\n" for q in CUBE_QUADS)
    rich = "# cube\no cube\n" + "".join(f"v {p}\n" for p in points_text()) + "vt 0 0\nvn 0 0 1\ng top\n"
    rich += "".join("f " + " ".join(f"{i + 1}/1/1" for i in t) + "\n" for t in CUBE_TRIANGLES[:6])
    rich += "g bottom\n" + "".join("f " + " ".join(f"{i - 8}//1" for i in t) + "\n" for t in CUBE_TRIANGLES[6:])
    return {"cube.obj": plain, "cube_groups.obj": rich}


def stl_ascii():
    out = "solid cube\n"
    for t in CUBE_TRIANGLES:
        out += " facet normal 0 0 0\n  outer loop\n"
        out += "".join("   vertex " + " ".join(str(c) for c in CUBE_POINTS[i]) + "\n" for i in t)
        out += "  endloop\n endfacet\n"
    return out + "endsolid cube\n"


def stl_binary(header):
    data = header.ljust(80, b" ")[:80] + struct.pack("<I", len(CUBE_TRIANGLES))
    for t in CUBE_TRIANGLES:
        data += struct.pack("<3f", 0, 0, 0)
        for i in t:
            data += struct.pack("<3f", *CUBE_POINTS[i])
        data += b"\0\0"
    return data


def msh():
    nodes = "".join(f"{i + 1}\n" for i in range(8)) + "".join(f"{p}\n" for p in points_text())
    elements = "".join(f"{k + 1} " + " ".join(str(i + 1) for i in t) + "\n" for k, t in enumerate(CUBE_TRIANGLES))
    return ("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n2 1 \"cube\"\n$EndPhysicalNames\n"
            "$Entities\n0 0 1 0\n1 0 0 0 1 1 1 1 1 0\n$EndEntities\n"
            f"$Nodes\n1 8 1 8\n2 1 0 8\n{nodes}$EndNodes\n"
            f"$Elements\n1 12 1 12\n2 1 2 12\n{elements}$EndElements\n")


def off(header="OFF", extra=""):
    """`extra`: per-vertex and per-face data after the numbers (colours), which readers skip."""
    out = f"{header}\n# cube\n8 6 12\n" + "".join(f"{p}{extra}\n" for p in points_text())
    return out + "".join("4 " + " ".join(str(i) for i in q) + extra + "\n" for q in CUBE_QUADS)


def ply_ascii():
    out = ("ply\nformat ascii 1.0\ncomment cube\nelement vertex 8\nproperty float x\nproperty float y\n"
           "property float z\nproperty uchar red\nelement face 6\nproperty list uchar int vertex_indices\n"
           "end_header\n")
    out += "".join(f"{p} 255\n" for p in points_text())
    return out + "".join("4 " + " ".join(str(i) for i in q) + "\n" for q in CUBE_QUADS)


def ply_binary(order):
    fmt = "binary_little_endian" if order == "<" else "binary_big_endian"
    head = (f"ply\nformat {fmt} 1.0\nelement vertex 8\nproperty double x\nproperty double y\n"
            "property double z\nelement face 6\nproperty list uchar uint vertex_index\nend_header\n").encode()
    body = b"".join(struct.pack(order + "3d", *p) for p in CUBE_POINTS)
    body += b"".join(struct.pack(order + "B4I", 4, *q) for q in CUBE_QUADS)
    return head + body


def vrml():
    coords = ", ".join(points_text())
    index = ", ".join(" ".join(str(i) for i in q) + " -1" for q in CUBE_QUADS)
    shape = (f"Shape {{ geometry IndexedFaceSet {{ coord Coordinate {{ point [ {coords} ] }} "
             f"coordIndex [ {index} ] }} }}")
    return ("#VRML V2.0 utf8\n# cube, used twice\n"
            f"Transform {{ translation 1 2 3 rotation 0 0 1 1.57 scale 2 2 2 children [ DEF CUBE {shape} ] }}\n"
            "Group { children [ Transform { translation -5 0 0 children [ USE CUBE ] } ] }\n")


def dxf():
    def pair(code, value):
        return f"{code:>3}\n{value}\n"
    out = pair(0, "SECTION") + pair(2, "ENTITIES")
    for t in CUBE_TRIANGLES[:6]:
        out += pair(0, "3DFACE") + pair(8, "0")
        corners = list(t) + [t[2]]
        for k, i in enumerate(corners):
            for axis, c in enumerate(CUBE_POINTS[i]):
                out += pair(10 + 10 * axis + k, c)
    # the other half as a polyface mesh
    out += pair(0, "POLYLINE") + pair(8, "0") + pair(66, 1) + pair(70, 64) + pair(71, 8) + pair(72, 6)
    for p in CUBE_POINTS:
        out += pair(0, "VERTEX") + pair(8, "0") + pair(10, p[0]) + pair(20, p[1]) + pair(30, p[2]) + pair(70, 192)
    for t in CUBE_TRIANGLES[6:]:
        out += pair(0, "VERTEX") + pair(8, "0") + pair(10, 0) + pair(20, 0) + pair(30, 0) + pair(70, 128)
        out += pair(71, t[0] + 1) + pair(72, t[1] + 1) + pair(73, t[2] + 1)
    out += pair(0, "SEQEND") + pair(0, "ENDSEC") + pair(0, "EOF")
    return out


def main():
    out = pathlib.Path(sys.argv[1])
    generated = {
        "fuzz_obj": obj_seeds(),
        "fuzz_stl": {"cube_ascii.stl": stl_ascii(), "cube_binary.stl": stl_binary(b"cube"),
                     "cube_binary_solid.stl": stl_binary(b"solid cube, binary")},
        "fuzz_msh": {"cube.msh": msh()},
        "fuzz_off": {"cube.off": off(), "cube_coff.off": off("COFF", " 1 0 0 1")},
        "fuzz_ply": {"cube_ascii.ply": ply_ascii(), "cube_le.ply": ply_binary("<"), "cube_be.ply": ply_binary(">")},
        "fuzz_vrml": {"cube.wrl": vrml()},
        "fuzz_dxf": {"cube.dxf": dxf()},
    }
    copied = {
        "fuzz_model": [*sorted((ROOT / "resources/examples").glob("*.json")),
                       *sorted((ROOT / "tests/cli/models").glob("*.json")),
                       *sorted((ROOT / "tests/cli/bad").glob("*.json"))],
        "fuzz_obj": [*(ROOT / "resources/examples/meshes").glob("*.obj"), *(ROOT / "tests/cli/models").glob("*.obj")],
        "fuzz_stl": [*(ROOT / "resources/examples/meshes").glob("*.stl")],
        "fuzz_msh": [*(ROOT / "tests/cli/models").glob("*.msh")],
    }
    for target in ["fuzz_model", *generated]:
        folder = out / target
        folder.mkdir(parents=True, exist_ok=True)
        for name, content in generated.get(target, {}).items():
            (folder / ("seed_" + name)).write_bytes(content if isinstance(content, bytes) else content.encode())
        files = copied.get(target, []) + sorted((ROOT / "tests/fuzz/regressions" / target).glob("*"))
        for f in files:
            if f.name.endswith(".expected.json"):
                continue  # reports, not models
            shutil.copyfile(f, folder / ("seed_" + f.name))
        print(f"{target}: {len(list(folder.iterdir()))} files")


if __name__ == "__main__":
    main()

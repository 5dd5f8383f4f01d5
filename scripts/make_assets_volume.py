#!/usr/bin/python3
"""Writes the example label volume of a steak, as NRRD and as MetaImage.

    /usr/bin/python3 scripts/make_assets_volume.py [output_dir]   (default: examples/assets)

Writes steak_labels.nrrd (attached header, raw uint8) and steak_labels.mhd + steak_labels.raw, the same image.
Labels: 0 air, 1 meat, 2 fat, 3 bone. The slab is 0.2 x 0.1 x 0.03 m at 2.5 mm voxels (80 x 40 x 12), centred
on the origin, with a 1 cm fat layer along its +y side and a T-shaped bone through its whole thickness, inside an
air border of 2 voxels in x and y and 1 voxel in z. Standard library only; the output is deterministic.
"""
import pathlib
import sys

SPACING = 0.0025  # metres
BORDER = (2, 2, 1)  # air voxels on each side, per axis
SLAB = (80, 40, 12)  # voxels
AIR, MEAT, FAT, BONE = 0, 1, 2, 3


def labels():
    """(dims, bytes) of the label image, x fastest."""
    dims = tuple(s + 2 * b for s, b in zip(SLAB, BORDER))
    bx, by, bz = BORDER
    sx, sy, sz = SLAB
    data = bytearray(dims[0] * dims[1] * dims[2])
    for k in range(dims[2]):
        for j in range(dims[1]):
            for i in range(dims[0]):
                x, y, z = i - bx, j - by, k - bz  # slab coordinates
                if not (0 <= x < sx and 0 <= y < sy and 0 <= z < sz):
                    continue
                label = MEAT
                if y >= sy - 4:  # 1 cm of fat along +y
                    label = FAT
                crossbar = 20 <= x < 60 and 24 <= y < 28
                stem = 38 <= x < 42 and 6 <= y < 24
                if crossbar or stem:
                    label = BONE
                data[i + dims[0] * (j + dims[1] * k)] = label
    return dims, bytes(data)


def first_centre(dims):
    """Centre of the first voxel, in metres: the image is centred on the origin."""
    return tuple(-0.5 * n * SPACING + 0.5 * SPACING for n in dims)


def write_nrrd(path, dims, data):
    o = first_centre(dims)
    header = (
        "NRRD0004\n"
        "# Steak label image (0 air, 1 meat, 2 fat, 3 bone), written by scripts/make_assets_volume.py\n"
        "type: uchar\n"
        "dimension: 3\n"
        "space dimension: 3\n"
        f"sizes: {dims[0]} {dims[1]} {dims[2]}\n"
        f"space directions: ({SPACING!r},0,0) (0,{SPACING!r},0) (0,0,{SPACING!r})\n"
        "kinds: space space space\n"
        "centers: cell cell cell\n"
        'labels: "x" "y" "z"\n'
        'space units: "m" "m" "m"\n'
        f"space origin: ({o[0]!r},{o[1]!r},{o[2]!r})\n"
        "encoding: raw\n"
        "label_names:=0 air, 1 meat, 2 fat, 3 bone\n"
        "\n"
    )
    path.write_bytes(header.encode("ascii") + data)


def write_metaimage(path, dims, data):
    o = first_centre(dims)
    raw = path.with_suffix(".raw")
    header = (
        "ObjectType = Image\n"
        "NDims = 3\n"
        "BinaryData = True\n"
        "BinaryDataByteOrderMSB = False\n"
        "CompressedData = False\n"
        "TransformMatrix = 1 0 0 0 1 0 0 0 1\n"
        f"Offset = {o[0]!r} {o[1]!r} {o[2]!r}\n"
        f"ElementSpacing = {SPACING!r} {SPACING!r} {SPACING!r}\n"
        f"DimSize = {dims[0]} {dims[1]} {dims[2]}\n"
        "ElementNumberOfChannels = 1\n"
        "ElementType = MET_UCHAR\n"
        f"ElementDataFile = {raw.name}\n"
    )
    path.write_text(header, encoding="ascii")
    raw.write_bytes(data)


def main():
    root = pathlib.Path(__file__).resolve().parent.parent
    out = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else root / "examples" / "assets"
    out.mkdir(parents=True, exist_ok=True)
    dims, data = labels()
    write_nrrd(out / "steak_labels.nrrd", dims, data)
    write_metaimage(out / "steak_labels.mhd", dims, data)
    counts = [data.count(bytes([label])) for label in (AIR, MEAT, FAT, BONE)]
    print(f"wrote {out}/steak_labels.nrrd, .mhd, .raw: {dims[0]}x{dims[1]}x{dims[2]} voxels of {SPACING} m; "
          f"voxels air {counts[0]}, meat {counts[1]}, fat {counts[2]}, bone {counts[3]}")


if __name__ == "__main__":
    main()

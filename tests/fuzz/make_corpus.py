#!/usr/bin/env python3
"""Writes the fuzz targets' seed corpora into tests/fuzz/corpus/<target>/ from small files the
cspz tool writes (a 3-joint inchworm, 7 samples per joint, every codec and mask scheme):

  tests/fuzz/make_corpus.py build/release/tools/cspz/cspz

container: the .cspz files; field_block, mask_block: (metadata, block) inputs of
tests/fuzz/block_input.h cut from them; npy, hdf5: the raw spaces; robot_json, scene_json: the
robot models the files carry (the inchworm, built in and as URDF), and their scenes; urdf: the
inchworm's URDF, with and without an SRDF. Inputs libFuzzer found (crashes made regression
tests) sit beside the seeds under other names and are kept, as are the seeds of codec versions
this build still reads but no longer writes (mask_block/lossless_v4_0, container/lossless_v4.cspz:
the tiled lossless mask without cells; mask_block/lossless_v5_0, container/lossless_v5.cspz: with
cells, without the counts of mixed cells)."""
import json
import os
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
CORPUS = os.path.join(HERE, "corpus")


def le64(b, at):
    return struct.unpack_from("<Q", b, at)[0]


def split(b):
    """The metadata text and each section's blocks, by doc/format.md's layout."""
    footer = len(b) - 64
    meta = b[le64(b, footer):le64(b, footer) + le64(b, footer + 8)]
    index = le64(b, footer + 16)
    counts = [le64(b, index + 16), le64(b, index + 32)]
    entries = [(le64(b, e), le64(b, e + 8)) for e in range(index + 40, index + 40 + 24 * sum(counts), 24)]
    blocks = [b[at:at + size] for at, size in entries]
    return meta, [blocks[:counts[0]], blocks[counts[0]:]]


def block_input(meta, number, block):
    return struct.pack("<I", len(meta)) + meta + struct.pack("<I", number) + block


def write(target, name, data):
    os.makedirs(os.path.join(CORPUS, target), exist_ok=True)
    with open(os.path.join(CORPUS, target, name), "wb") as f:
        f.write(data)


def main():
    tool = os.path.abspath(sys.argv[1])
    with tempfile.TemporaryDirectory() as tmp:
        run = lambda *args: subprocess.run([tool, *args], check=True, cwd=tmp, stdout=subprocess.DEVNULL)
        run("sample", "--robot", "inchworm", "--dof", "3", "--samples", "7", "-o", "raw.h5")
        files = {
            "raw": ["pack", "raw.h5", "--block", "4"],
            "dct_lossless": ["compress", "raw.h5", "--field-codec", "dct", "--mask", "lossless", "--block", "4"],
            "tt_conservative": ["compress", "raw.h5", "--field-codec", "tt", "--mask", "conservative"],
            "dct_hull": ["compress", "raw.h5", "--field-codec", "dct", "--mask", "hull"],
            "analytic": ["compress", "--robot", "inchworm", "--dof", "3", "--samples", "7", "--mask", "analytic"],
        }
        for name, args in files.items():
            run(*args, "-o", name + ".cspz")
            with open(os.path.join(tmp, name + ".cspz"), "rb") as f:
                b = f.read()
            write("container", name + ".cspz", b)
            meta, sections = split(b)
            for target, blocks in (("field_block", sections[0]), ("mask_block", sections[1])):
                for number in sorted({0, len(blocks) // 2}) if blocks else []:
                    write(target, f"{name}_{number}", block_input(meta, number, blocks[number]))
            m = json.loads(meta)
            if m["sections"]["mask"]["codec"] == "mask-conservative":
                # The same block as the lossless scheme's untiled version 3, which older files hold.
                m["sections"]["mask"].update(codec="mask-lossless", codec_id=2)
                m["sections"]["mask"]["params"].update(scheme="lossless", codec_version=3)
                write("mask_block", "lossless_v3_0", block_input(json.dumps(m).encode(), 0, sections[1][0]))
            if name == "analytic":
                write("robot_json", "inchworm3.json", json.dumps(m["robot"]).encode())
                write("scene_json", "default.json", json.dumps(m["robot"]["scene"]).encode())
        run("decompress", "dct_lossless.cspz", "-o", "space.npy")
        for npy in ("space.npy", "space.mask.npy"):
            with open(os.path.join(tmp, npy), "rb") as f:
                write("npy", npy, f.read())
        with open(os.path.join(tmp, "raw.h5"), "rb") as f:
            write("hdf5", "raw.h5", f.read())
        # The inchworm as a URDF chain, whose model's JSON carries the URDF text.
        run("robot", "inchworm", "--dof", "3", "--urdf", "inchworm.urdf")
        run("sample", "--urdf", "inchworm.urdf", "--base", "foot", "--tip", "free_foot", "--samples", "3", "-o",
            "urdf.h5")
        run("pack", "urdf.h5", "-o", "urdf.cspz")
        with open(os.path.join(tmp, "urdf.cspz"), "rb") as f:
            write("robot_json", "urdf_inchworm3.json", json.dumps(json.loads(split(f.read())[0])["robot"]).encode())
        # The files `cspz sample --urdf --base --tip --srdf` reads, as tests/fuzz/urdf_fuzz.cpp takes them.
        with open(os.path.join(tmp, "inchworm.urdf"), "rb") as f:
            urdf = b"foot\nfree_foot\n" + f.read()
        write("urdf", "inchworm3.txt", urdf)
        srdf = (b'<robot name="inchworm_3">\n  <disable_collisions link1="link_1" link2="link_2" reason="Adjacent"/>\n'
                b'  <disable_collisions link1="foot" link2="link_3" reason="Never"/>\n</robot>\n')
        write("urdf", "inchworm3_srdf.txt", urdf.rstrip(b"\n") + b"\nSRDF\n" + srdf)


if __name__ == "__main__":
    main()
